#include "host/io/calibration.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <string>

#include "host/io/sensor_yaml.hpp"
#include "host/report.hpp"

namespace thinobs {
namespace fs = std::filesystem;

namespace {

// Kalibr's camchain YAML.
struct Kalibr {
  const fs::path& file;

  static int line(const YAML::Node& n) { return n.Mark().line + 1; }

  YAML::Node key(const YAML::Node& map, const std::string& camera, const char* name) const {
    const YAML::Node n = map[name];
    if (!n) throw InputError::at(file, line(map), camera + ": missing key '" + name + "'");
    return n;
  }

  std::vector<double> numbers(const YAML::Node& n, std::size_t count, const std::string& what) const {
    if (!n.IsSequence() || n.size() != count)
      throw InputError::at(file, line(n), what + ": expected a list of " + std::to_string(count) + " numbers");
    std::vector<double> v;
    for (const auto& e : n) {
      try {
        v.push_back(e.as<double>());
      } catch (const YAML::Exception&) {
        throw InputError::at(file, line(e), what + ": expected a number");
      }
      if (!std::isfinite(v.back())) throw InputError::at(file, line(e), what + ": expected a finite number");
    }
    return v;
  }

  // A 4x4 matrix as Kalibr writes it: four rows of four.
  Eigen::Isometry3d transform(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence() || n.size() != 4) throw InputError::at(file, line(n), what + ": expected 4 rows of 4 numbers");
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      const std::vector<double> row = numbers(n[r], 4, what + " row " + std::to_string(r + 1));
      for (int c = 0; c < 4; ++c) m(r, c) = row[c];
    }
    return yaml::rigid_transform(m, file, line(n), what);
  }

  PinholeCamera camera(const YAML::Node& n, const std::string& name) const {
    PinholeCamera c;
    const std::string model = key(n, name, "camera_model").as<std::string>();
    if (model != "pinhole")
      throw InputError::at(file, line(n["camera_model"]),
                           name + ": camera_model '" + model + "' is not supported (pinhole, with radtan or equidistant)");
    const auto res = numbers(key(n, name, "resolution"), 2, name + ".resolution");
    c.width = static_cast<int>(res[0]), c.height = static_cast<int>(res[1]);
    const auto k = numbers(key(n, name, "intrinsics"), 4, name + ".intrinsics");
    c.fu = k[0], c.fv = k[1], c.cu = k[2], c.cv = k[3];
    yaml::check_intrinsics(c, file, line(n["intrinsics"]), name);
    const std::string distortion = key(n, name, "distortion_model").as<std::string>();
    if (distortion == "equidistant") c.distortion_model = DistortionModel::equidistant;
    else if (distortion != "radtan" && distortion != "none")
      throw InputError::at(file, line(n["distortion_model"]),
                           name + ": distortion_model '" + distortion + "' is not supported (radtan or equidistant)");
    if (distortion != "none") {
      const auto d = numbers(key(n, name, "distortion_coeffs"), 4, name + ".distortion_coeffs");
      for (int i = 0; i < 4; ++i) c.distortion[i] = d[i];
    }
    return c;
  }

  StereoCalibration read(const YAML::Node& root) const {
    StereoCalibration cal;
    const YAML::Node cam0 = root["cam0"], cam1 = root["cam1"];
    cal.left = camera(cam0, "cam0");
    const YAML::Node left_imu = cam0["T_cam_imu"];
    if (left_imu) {
      cal.reference = StereoCalibration::Reference::imu;
      cal.left.T_BS = transform(left_imu, "cam0.T_cam_imu").inverse();
    }
    if (!cam1) return cal;
    PinholeCamera right = camera(cam1, "cam1");
    // The stereo calibration itself where there is one; the IMU's otherwise.
    if (cam1["T_cn_cnm1"]) right.T_BS = cal.left.T_BS * transform(cam1["T_cn_cnm1"], "cam1.T_cn_cnm1").inverse();
    else if (cam1["T_cam_imu"] && left_imu) right.T_BS = transform(cam1["T_cam_imu"], "cam1.T_cam_imu").inverse();
    else throw InputError::at(file, line(cam1), "cam1: neither T_cn_cnm1 nor (with cam0's) T_cam_imu: where it sits is unknown");
    cal.right = right;
    return cal;
  }
};

// OpenCV's FileStorage stereo calibration.
struct OpenCvStereo {
  const fs::path& file;

  cv::Mat matrix(const cv::FileStorage& fs, const char* name, int rows, int cols) const {
    cv::Mat m;
    fs[name] >> m;
    if (m.empty()) throw InputError::at(file, 0, std::string("missing matrix '") + name + "'");
    m.convertTo(m, CV_64F);
    if (m.rows * m.cols != rows * cols || (m.rows != rows && m.cols != rows))
      throw InputError::at(file, 0, std::string(name) + " is " + std::to_string(m.rows) + "x" + std::to_string(m.cols) +
                                        ", expected " + std::to_string(rows) + "x" + std::to_string(cols));
    if (!cv::checkRange(m)) throw InputError::at(file, 0, std::string(name) + ": expected finite numbers");
    return m.reshape(1, rows);
  }

  PinholeCamera camera(const cv::FileStorage& fs, const char* K_name, const char* D_name, int width, int height,
                       DistortionModel model) const {
    PinholeCamera c;
    c.width = width, c.height = height;
    const cv::Mat K = matrix(fs, K_name, 3, 3);
    c.fu = K.at<double>(0, 0), c.fv = K.at<double>(1, 1), c.cu = K.at<double>(0, 2), c.cv = K.at<double>(1, 2);
    yaml::check_intrinsics(c, file, 0, K_name);
    c.distortion_model = model;
    cv::Mat D;
    fs[D_name] >> D;
    if (D.empty()) throw InputError::at(file, 0, std::string("missing matrix '") + D_name + "'");
    D.convertTo(D, CV_64F);
    D = D.reshape(1, 1);
    // k1 k2 p1 p2 [k3 ...]: the model here has no k3 and beyond, so they must be zero.
    if (D.cols < 4) throw InputError::at(file, 0, std::string(D_name) + ": expected 4 coefficients");
    for (int i = 4; i < D.cols; ++i)
      if (D.at<double>(0, i) != 0)
        throw InputError::at(file, 0, std::string(D_name) + ": coefficient " + std::to_string(i + 1) +
                                          " is not zero; only k1 k2 p1 p2 (or equidistant's k1..k4) are supported");
    for (int i = 0; i < 4; ++i) c.distortion[i] = D.at<double>(0, i);
    return c;
  }

  StereoCalibration read() const {
    try {
      return parse();
    } catch (const cv::Exception& e) {  // a node of another type than asked for
      throw InputError::at(file, 0, std::string("not a readable OpenCV stereo calibration: ") + e.what());
    }
  }

  StereoCalibration parse() const {
    cv::FileStorage fs;
    fs.open(file.string(), cv::FileStorage::READ);
    if (!fs.isOpened()) throw InputError::at(file, 0, "not a readable OpenCV FileStorage file");
    const int width = static_cast<int>(fs["image_width"].real()), height = static_cast<int>(fs["image_height"].real());
    if (fs["image_width"].empty() || fs["image_height"].empty())
      throw InputError::at(file, 0, "missing image_width or image_height (the size the calibration is for)");
    DistortionModel model = DistortionModel::radial_tangential;
    if (!fs["distortion_model"].empty()) {
      const std::string name = fs["distortion_model"].string();
      if (name == "equidistant" || name == "fisheye") model = DistortionModel::equidistant;
      else if (name != "radtan" && name != "radial-tangential")
        throw InputError::at(file, 0, "distortion_model '" + name + "' is not supported (radtan or equidistant)");
    }
    StereoCalibration cal;
    cal.left = camera(fs, "K1", "D1", width, height, model);
    if (fs["K2"].empty()) return cal;
    PinholeCamera right = camera(fs, "K2", "D2", width, height, model);
    const cv::Mat R = matrix(fs, "R", 3, 3), T = matrix(fs, "T", 3, 1);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m(i, j) = R.at<double>(i, j);
      m(i, 3) = T.at<double>(i, 0);
    }
    right.T_BS = yaml::rigid_transform(m, file, 0, "R, T").inverse();  // X1 = R X0 + T: cam1 <- cam0
    cal.right = right;
    return cal;
  }
};

}  // namespace

StereoCalibration read_calibration(const fs::path& file) {
  if (fs::is_directory(file)) {
    StereoCalibration cal;
    cal.reference = StereoCalibration::Reference::body;
    cal.left = yaml::read_camera(file / "cam0" / "sensor.yaml");
    if (fs::exists(file / "cam1" / "sensor.yaml")) cal.right = yaml::read_camera(file / "cam1" / "sensor.yaml");
    return cal;
  }
  std::ifstream in(file);
  if (!in) throw InputError::at(file, 0, fs::exists(file) ? "cannot be read" : "file is missing");
  std::string first;
  std::getline(in, first);
  if (first.rfind("%YAML:1", 0) == 0 || first.rfind("%YAML 1", 0) == 0) return OpenCvStereo{file}.read();
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    if (root.IsMap() && root["cam0"]) return Kalibr{file}.read(root);
    if (root.IsMap() && root["K1"]) return OpenCvStereo{file}.read();
  } catch (const YAML::Exception& e) {
    throw InputError::at(file, e.mark.line + 1, "unexpected YAML structure (" + e.msg + ")");
  }
  throw InputError::at(file, 0, "neither a Kalibr camchain (cam0: ...) nor an OpenCV stereo calibration (K1, D1, ...)");
}

StereoCalibration in_body_frame(StereoCalibration c, const Eigen::Isometry3d& T_B_imu, const Eigen::Isometry3d& T_B_left) {
  if (c.reference == StereoCalibration::Reference::body) return c;
  const Eigen::Isometry3d& base = c.reference == StereoCalibration::Reference::imu ? T_B_imu : T_B_left;
  c.left.T_BS = base * c.left.T_BS;
  if (c.right) c.right->T_BS = base * c.right->T_BS;
  return c;
}

}  // namespace thinobs
