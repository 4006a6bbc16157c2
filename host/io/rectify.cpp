#include "host/io/rectify.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace thinobs {

namespace {

cv::Matx33d intrinsics(const PinholeCamera& c) { return {c.fu, 0, c.cu, 0, c.fv, c.cv, 0, 0, 1}; }
cv::Vec4d distortion(const PinholeCamera& c) { return {c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3]}; }
bool fisheye(const PinholeCamera& c) { return c.distortion_model == DistortionModel::equidistant; }
bool zero_distortion(const PinholeCamera& c) {
  for (double d : c.distortion)
    if (d != 0) return false;
  return true;
}

// right camera <- left camera
Eigen::Isometry3d right_from_left(const PinholeCamera& left, const PinholeCamera& right) {
  return right.T_BS.inverse() * left.T_BS;
}

// What a hand-made calibration gets wrong that rectification would silently
// turn into a blind detector: the cameras swapped, or not side by side.
void check_stereo_pair(const Eigen::Isometry3d& right_from_left) {
  const Eigen::Vector3d c = -(right_from_left.linear().transpose() * right_from_left.translation());  // cam1 in cam0's axes
  if (!(c.norm() > 0)) throw std::invalid_argument("cam0 and cam1 are at the same place (T_BS): no baseline");
  if (std::abs(c.x()) < std::max(std::abs(c.y()), std::abs(c.z())))
    throw std::invalid_argument("cam1 sits at (" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " +
                                std::to_string(c.z()) +
                                ") m from cam0, in cam0's axes (T_BS): not beside it along x, so their rows cannot be aligned");
  if (c.x() < 0)
    throw std::invalid_argument("cam1 sits " + std::to_string(-c.x()) +
                                " m to the left of cam0 (T_BS): the cameras look swapped; cam0 must be the left one");
  const double angle_deg = Eigen::AngleAxisd(right_from_left.linear()).angle() * 180 / 3.14159265358979323846;
  if (angle_deg > 30)
    throw std::invalid_argument("cam0 and cam1 look " + std::to_string(angle_deg) +
                                " degrees apart (T_BS): not a stereo pair");
}

}  // namespace

bool Rectifier::already_rectified(const PinholeCamera& l, const PinholeCamera& r) {
  if (!zero_distortion(l) || !zero_distortion(r)) return false;
  if (l.width != r.width || l.height != r.height || l.fu != r.fu || l.fv != r.fv || l.cu != r.cu || l.cv != r.cv)
    return false;
  const Eigen::Isometry3d T = right_from_left(l, r);
  const Eigen::Vector3d t = T.translation();
  const double tol = 1e-9;
  return (T.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < tol && t.x() < 0 &&
         std::abs(t.y()) < tol * std::abs(t.x()) + tol && std::abs(t.z()) < tol * std::abs(t.x()) + tol;
}

Rectifier::Rectifier(const PinholeCamera& left, const std::optional<PinholeCamera>& right) {
  geometry_.width = left.width;
  geometry_.height = left.height;
  const cv::Size size(left.width, left.height);

  if (!right) {
    geometry_.T_B_C = left.T_BS;
    if (zero_distortion(left)) {
      pass_through_ = true;
      geometry_.fx = left.fu, geometry_.fy = left.fv, geometry_.cx = left.cu, geometry_.cy = left.cv;
      return;
    }
    cv::Mat K;
    if (fisheye(left)) {
      cv::fisheye::estimateNewCameraMatrixForUndistortRectify(intrinsics(left), distortion(left), size, cv::Matx33d::eye(), K,
                                                              0.0);
      cv::fisheye::initUndistortRectifyMap(intrinsics(left), distortion(left), cv::Matx33d::eye(), K, size, CV_16SC2,
                                           map_left_x_, map_left_y_);
    } else {
      K = cv::getOptimalNewCameraMatrix(intrinsics(left), distortion(left), size, 0.0);
      cv::initUndistortRectifyMap(intrinsics(left), distortion(left), cv::Mat(), K, size, CV_16SC2, map_left_x_,
                                  map_left_y_);
    }
    geometry_.fx = K.at<double>(0, 0), geometry_.fy = K.at<double>(1, 1);
    geometry_.cx = K.at<double>(0, 2), geometry_.cy = K.at<double>(1, 2);
    return;
  }

  if (right->width != left.width || right->height != left.height)
    throw std::invalid_argument("cam0 and cam1 have different resolutions");

  check_stereo_pair(right_from_left(left, *right));
  if (already_rectified(left, *right)) {
    pass_through_ = true;
    geometry_.fx = left.fu, geometry_.fy = left.fv, geometry_.cx = left.cu, geometry_.cy = left.cv;
    geometry_.baseline = -right_from_left(left, *right).translation().x();
    geometry_.T_B_C = left.T_BS;
    return;
  }

  const Eigen::Isometry3d T = right_from_left(left, *right);
  cv::Matx33d R;
  cv::Vec3d t;
  for (int i = 0; i < 3; ++i) {
    t[i] = T.translation()[i];
    for (int j = 0; j < 3; ++j) R(i, j) = T.linear()(i, j);
  }
  cv::Mat R1, R2, P1, P2, Q;
  if (fisheye(left) != fisheye(*right))
    throw std::invalid_argument("cam0 and cam1 use different distortion models: rectify them with one model");
  if (fisheye(left)) {
    // balance = 0: the rectified view holds only pixels that see the scene, as alpha = 0 below.
    cv::fisheye::stereoRectify(intrinsics(left), distortion(left), intrinsics(*right), distortion(*right), size, R, t, R1,
                               R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, size, 0.0, 1.0);
    cv::fisheye::initUndistortRectifyMap(intrinsics(left), distortion(left), R1, P1, size, CV_16SC2, map_left_x_,
                                         map_left_y_);
    cv::fisheye::initUndistortRectifyMap(intrinsics(*right), distortion(*right), R2, P2, size, CV_16SC2, map_right_x_,
                                         map_right_y_);
  } else {
    // alpha = 0: every rectified pixel sees the scene, no black border that would make edges.
    cv::stereoRectify(intrinsics(left), distortion(left), intrinsics(*right), distortion(*right), size, R, t, R1, R2, P1,
                      P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0, size);
    cv::initUndistortRectifyMap(intrinsics(left), distortion(left), R1, P1, size, CV_16SC2, map_left_x_, map_left_y_);
    cv::initUndistortRectifyMap(intrinsics(*right), distortion(*right), R2, P2, size, CV_16SC2, map_right_x_,
                                map_right_y_);
  }
  geometry_.fx = P1.at<double>(0, 0), geometry_.fy = P1.at<double>(1, 1);
  geometry_.cx = P1.at<double>(0, 2), geometry_.cy = P1.at<double>(1, 2);
  geometry_.baseline = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  // The rectified left camera is the original one turned by R1 (x_rect = R1 x_orig).
  Eigen::Matrix3d R1e;
  cv::cv2eigen(R1, R1e);
  Eigen::Isometry3d C_rect = Eigen::Isometry3d::Identity();
  C_rect.linear() = R1e.transpose();
  geometry_.T_B_C = left.T_BS * C_rect;
}

cv::Mat Rectifier::apply(const cv::Mat& grey, const cv::Mat& map_x, const cv::Mat& map_y) const {
  if (grey.cols != geometry_.width || grey.rows != geometry_.height)
    throw std::invalid_argument("image size " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
                                " differs from sensor.yaml's " + std::to_string(geometry_.width) + "x" +
                                std::to_string(geometry_.height));
  if (pass_through_) return grey;
  cv::Mat out;
  cv::remap(grey, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

}  // namespace thinobs
