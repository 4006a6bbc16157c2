#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fixtures.hpp"
#include "host/io/calibration.hpp"
#include "host/io/sensor_yaml.hpp"
#include "host/io/sequence.hpp"
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <fstream>

using namespace thinobs;
namespace fs = std::filesystem;

namespace {

// |y_left - y_right| of corners tracked from the left view into the right one
// (pyramidal Lucas-Kanade, sub-pixel; kept only when tracking back returns to the start).
std::vector<double> row_differences(const cv::Mat& left, const cv::Mat& right) {
  std::vector<cv::Point2f> pl, pr, back;
  cv::goodFeaturesToTrack(left, pl, 800, 0.01, 8);
  cv::cornerSubPix(left, pl, {5, 5}, {-1, -1}, {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01});
  std::vector<uchar> ok, ok_back;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(left, right, pl, pr, ok, err, {21, 21}, 3);
  cv::calcOpticalFlowPyrLK(right, left, pr, back, ok_back, err, {21, 21}, 3);
  std::vector<double> dy;
  for (std::size_t i = 0; i < pl.size(); ++i) {
    if (!ok[i] || !ok_back[i] || cv::norm(back[i] - pl[i]) > 0.1) continue;
    const double disparity = pl[i].x - pr[i].x;
    if (disparity < 0 || disparity > 120) continue;
    dy.push_back(std::abs(pl[i].y - pr[i].y));
  }
  std::sort(dy.begin(), dy.end());
  return dy;
}

}  // namespace

TEST(Rectify, EurocPairGetsRowAlignedEpipolarLines) {
  const Sequence s = Sequence::open(test::data_dir() / "euroc-v1-01-excerpt");
  ASSERT_FALSE(s.rectifier().pass_through());
  const auto f = s.load(0);
  ASSERT_TRUE(f);
  const auto dy = row_differences(f->left, f->right);
  ASSERT_GT(dy.size(), 100u);
  const double median = dy[dy.size() / 2], p90 = dy[dy.size() * 9 / 10];
  EXPECT_LT(median, 0.5);
  EXPECT_LT(p90, 1.0);
  // The raw pair is not row-aligned: the same test on it must see a larger error.
  const cv::Mat raw_l = cv::imread((test::data_dir() / "euroc-v1-01-excerpt/mav0/cam0/data/1403715273262142976.png").string(),
                                   cv::IMREAD_GRAYSCALE);
  const cv::Mat raw_r = cv::imread((test::data_dir() / "euroc-v1-01-excerpt/mav0/cam1/data/1403715273262142976.png").string(),
                                   cv::IMREAD_GRAYSCALE);
  const auto raw = row_differences(raw_l, raw_r);
  ASSERT_GT(raw.size(), 100u);
  EXPECT_GT(raw[raw.size() / 2], 2 * median);
  RecordProperty("rectified_median_dy", std::to_string(median));
  RecordProperty("raw_median_dy", std::to_string(raw[raw.size() / 2]));
}

TEST(Rectify, RectifiedPairPassesThroughBitForBit) {
  const auto dir = test::generated("pole", 2);
  const Sequence s = Sequence::open(dir);
  ASSERT_TRUE(s.rectifier().pass_through());
  const auto f = s.load(1);
  ASSERT_TRUE(f);
  const std::string name = std::to_string(f->t) + ".png";
  const cv::Mat l = cv::imread((dir / "mav0/cam0/data" / name).string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat r = cv::imread((dir / "mav0/cam1/data" / name).string(), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(l.size(), f->left.size());
  EXPECT_EQ(std::memcmp(l.data, f->left.data, l.total()), 0);
  EXPECT_EQ(std::memcmp(r.data, f->right.data, r.total()), 0);
  EXPECT_EQ(s.geometry().cx, s.left_camera().cu);
}

TEST(Rectify, AlreadyRectifiedNeedsEveryCondition) {
  PinholeCamera l;
  l.width = 640, l.height = 480, l.fu = l.fv = 500, l.cu = 319.5, l.cv = 239.5;
  PinholeCamera r = l;
  r.T_BS.translation() = Eigen::Vector3d(0.12, 0, 0);
  EXPECT_TRUE(Rectifier::already_rectified(l, r));
  PinholeCamera d = r;
  d.distortion[0] = 1e-3;
  EXPECT_FALSE(Rectifier::already_rectified(l, d));
  PinholeCamera k = r;
  k.fu = 501;
  EXPECT_FALSE(Rectifier::already_rectified(l, k));
  PinholeCamera rot = r;
  rot.T_BS.linear() = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_FALSE(Rectifier::already_rectified(l, rot));
  PinholeCamera up = r;
  up.T_BS.translation().y() = 0.01;
  EXPECT_FALSE(Rectifier::already_rectified(l, up));
  // Rectifying a slightly rotated pair gives the baseline back.
  const Rectifier rect(l, rot);
  EXPECT_NEAR(rect.geometry().baseline, 0.12, 1e-9);
}

TEST(Rectify, ASwappedOrStackedPairIsNamed) {
  PinholeCamera l;
  l.width = 640, l.height = 480, l.fu = l.fv = 500, l.cu = 319.5, l.cv = 239.5;
  const auto error_of = [&](const PinholeCamera& r) {
    try {
      Rectifier rect(l, r);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  PinholeCamera swapped = l;
  swapped.T_BS.translation() = Eigen::Vector3d(-0.12, 0, 0);
  EXPECT_NE(error_of(swapped).find("the cameras look swapped"), std::string::npos) << error_of(swapped);
  PinholeCamera stacked = l;
  stacked.T_BS.translation() = Eigen::Vector3d(0.01, 0.12, 0);
  EXPECT_NE(error_of(stacked).find("not beside it along x"), std::string::npos) << error_of(stacked);
  PinholeCamera same = l;
  EXPECT_NE(error_of(same).find("at the same place"), std::string::npos) << error_of(same);
  PinholeCamera apart = l;
  apart.T_BS.translation() = Eigen::Vector3d(0.12, 0, 0);
  apart.T_BS.linear() = Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NE(error_of(apart).find("degrees apart"), std::string::npos) << error_of(apart);
  PinholeCamera good = l;
  good.T_BS.translation() = Eigen::Vector3d(0.12, 0.002, 0);
  EXPECT_EQ(error_of(good), "accepted");
}

// A Kalibr camchain and an OpenCV FileStorage file of the excerpt's cameras
// (tests/data/calibration/) replace its sensor.yaml files: the same rectified
// geometry, and rows aligned as well.
TEST(Calibration, KalibrAndOpenCvFilesRectifyTheEurocExcerptAsItsSensorYaml) {
  const fs::path excerpt = test::data_dir() / "euroc-v1-01-excerpt";
  const Sequence own = Sequence::open(excerpt);
  for (const char* name : {"euroc-kalibr-camchain.yaml", "euroc-opencv-stereo.yml"}) {
    SCOPED_TRACE(name);
    const Sequence s = Sequence::open(excerpt, {}, test::data_dir() / "calibration" / name);
    const RectifiedGeometry &a = s.geometry(), &b = own.geometry();
    EXPECT_NEAR(a.fx, b.fx, 1e-6 * b.fx);
    EXPECT_NEAR(a.cy, b.cy, 1e-6 * b.cy);
    EXPECT_NEAR(a.baseline, b.baseline, 1e-9);
    // The OpenCV file knows no IMU: the left camera keeps cam0's sensor.yaml place.
    EXPECT_LT((a.T_B_C.matrix() - b.T_B_C.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    const auto f = s.load(0);
    ASSERT_TRUE(f);
    const auto dy = row_differences(f->left, f->right);
    ASSERT_GT(dy.size(), 100u);
    EXPECT_LT(dy[dy.size() / 2], 0.5);
    EXPECT_LT(dy[dy.size() * 9 / 10], 1.0);
  }
}

namespace {

// A TUM-VI-like fisheye pair (512x512, equidistant) as Kalibr writes it; cam1 0.1 m to the right.
const char* kFisheyeCamchain = R"(cam0:
  camera_model: pinhole
  distortion_model: equidistant
  distortion_coeffs: [0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202, 0.00020293673591811182]
  intrinsics: [190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504]
  resolution: [512, 512]
cam1:
  T_cn_cnm1:
  - [0.9999994, -0.0003491, 0.0010472, -0.1]
  - [0.0003494, 0.9999998, -0.0003490, 0.0]
  - [-0.0010471, 0.0003494, 0.9999994, 0.0]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  distortion_model: equidistant
  distortion_coeffs: [0.0034003170790442797, 0.001766278153474962, -0.00266312569781606, 0.0003299517423931039]
  intrinsics: [190.44236969414825, 190.4344384721956, 252.59949716835982, 254.91723064636983]
  resolution: [512, 512]
)";

cv::Point2d centroid(const cv::Mat& grey) {
  const cv::Moments m = cv::moments(grey);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

}  // namespace

// Points seen through the fisheye lenses (cv::fisheye::projectPoints) land,
// after rectification, on one row in both views, at the disparity B f / Z.
TEST(Calibration, AnEquidistantPairIsReadAndRectified) {
  const fs::path file = test::scratch("fisheye") / "camchain.yaml";
  test::write_file(file, kFisheyeCamchain);
  const StereoCalibration c = read_calibration(file);
  ASSERT_EQ(c.left.distortion_model, DistortionModel::equidistant);
  ASSERT_TRUE(c.right);
  const Rectifier rect(c.left, c.right);
  const RectifiedGeometry& g = rect.geometry();
  EXPECT_NEAR(g.baseline, 0.1, 1e-6);
  const Eigen::Isometry3d T_right_left = c.right->T_BS.inverse() * c.left.T_BS;
  cv::Mat rvec, R;
  cv::eigen2cv(Eigen::Matrix3d(T_right_left.linear()), R);
  cv::Rodrigues(R, rvec);
  const cv::Vec3d tvec(T_right_left.translation().x(), T_right_left.translation().y(), T_right_left.translation().z());
  const auto K = [](const PinholeCamera& p) { return cv::Matx33d(p.fu, 0, p.cu, 0, p.fv, p.cv, 0, 0, 1); };
  const auto D = [](const PinholeCamera& p) { return cv::Vec4d(p.distortion[0], p.distortion[1], p.distortion[2], p.distortion[3]); };
  for (const double z : {1.5, 3.0})
    for (const double x : {-0.6, 0.0, 0.6})
      for (const double y : {-0.4, 0.3}) {
        const std::vector<cv::Point3d> X{{x * z / 1.5, y * z / 1.5, z}};
        std::vector<cv::Point2d> in_left, in_right;
        cv::fisheye::projectPoints(X, in_left, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K(c.left), D(c.left));
        cv::fisheye::projectPoints(X, in_right, rvec, tvec, K(*c.right), D(*c.right));
        cv::Mat1b left(512, 512, uchar(0)), right(512, 512, uchar(0));
        cv::circle(left, cv::Point(cvRound(in_left[0].x * 16), cvRound(in_left[0].y * 16)), 3 * 16, 255, cv::FILLED, cv::LINE_AA, 4);
        cv::circle(right, cv::Point(cvRound(in_right[0].x * 16), cvRound(in_right[0].y * 16)), 3 * 16, 255, cv::FILLED, cv::LINE_AA, 4);
        const cv::Point2d l = centroid(rect.left(left)), r = centroid(rect.right(right));
        EXPECT_LT(std::abs(l.y - r.y), 0.3) << "point " << x << "," << y << "," << z;
        EXPECT_NEAR(l.x - r.x, g.baseline * g.fx / z, 0.05 * g.baseline * g.fx / z) << "point " << x << "," << y << "," << z;
      }
  // The same model in a sequence's sensor.yaml is read too.
  yaml::write_camera(file.parent_path() / "sensor.yaml", c.left, "fisheye");
  EXPECT_EQ(yaml::read_camera(file.parent_path() / "sensor.yaml").distortion_model, DistortionModel::equidistant);
}

TEST(Calibration, BadFilesAreNamedWithWhatIsWrong) {
  const fs::path dir = test::scratch("bad_calibration");
  const auto error_of = [&](const std::string& name, const std::string& text) {
    test::write_file(dir / name, text);
    try {
      read_calibration(dir / name);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string kalibr = kFisheyeCamchain;
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = kalibr;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const std::vector<std::pair<std::string, std::string>> cases{
      {replaced("camera_model: pinhole", "camera_model: omni"), "cam0: camera_model 'omni' is not supported"},
      {replaced("distortion_model: equidistant", "distortion_model: fov"), "cam0: distortion_model 'fov' is not supported"},
      {replaced("[0.9999994, -0.0003491, 0.0010472, -0.1]", "[2.0, 0.0, 0.0, -0.1]"), "cam1.T_cn_cnm1 rotation is not a rotation"},
      {replaced("  T_cn_cnm1:", "  T_other:"), "cam1: neither T_cn_cnm1 nor"},
      {replaced("resolution: [512, 512]", "resolution: [512]"), "cam0.resolution: expected a list of 2 numbers"},
      {"%YAML:1.0\nimage_width: 752\nimage_height: 480\nK1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ 458, 0, 367, 0, 457, 248, 0, 0, 1 ]\nD1: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
       "   data: [ -0.28, 0.07, 0.0, 0.0, 0.1 ]\n",
       "D1: coefficient 5 is not zero"},
      {"%YAML:1.0\nimage_width: 752\nK1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1, 0, 1, 0, 1, 1, 0, 0, 1 ]\n",
       "missing image_width or image_height"},
      {"focal: 3\n", "neither a Kalibr camchain"},
  };
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const std::string name = "case" + std::to_string(i++) + ".yaml";
    const std::string e = error_of(name, text);
    EXPECT_NE(e.find((dir / name).string() + ":"), std::string::npos) << e;
    EXPECT_NE(e.find(expected), std::string::npos) << e;
  }
  // The OpenCV file without its extrinsics, and a file that is not there.
  std::ifstream in(test::data_dir() / "calibration" / "euroc-opencv-stereo.yml");
  std::string opencv((std::istreambuf_iterator<char>(in)), {});
  opencv.erase(opencv.find("T: !!opencv-matrix"));
  EXPECT_NE(error_of("no_t.yml", opencv).find("missing matrix 'T'"), std::string::npos) << error_of("no_t.yml", opencv);
  try {
    read_calibration(dir / "absent.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "absent.yaml").string() + ": file is missing");
  }
}
