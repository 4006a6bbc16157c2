#include "host/io/sensor_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "host/report.hpp"

namespace thinobs::yaml {
namespace fs = std::filesystem;

namespace {

YAML::Node load(const fs::path& file) {
  if (!fs::exists(file)) throw InputError::at(file, 0, "file is missing");
  try {
    YAML::Node n = YAML::LoadFile(file.string());
    if (!n.IsMap()) throw InputError::at(file, 0, "expected a map of keys");
    return n;
  } catch (const YAML::Exception& e) {
    throw InputError::at(file, e.mark.line + 1, e.msg);
  }
}

int line_of(const YAML::Node& n) { return n.Mark().line + 1; }

// A reader's body, with yaml-cpp's own errors (a list where a key was
// expected, a map where a word was) turned into ones that name the file.
template <class Read>
auto guarded(const fs::path& file, Read read) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    throw InputError::at(file, e.mark.line + 1, "unexpected YAML structure (" + e.msg + ")");
  }
}

YAML::Node key(const YAML::Node& root, const char* name, const fs::path& file) {
  YAML::Node n = root[name];
  if (!n) throw InputError::at(file, 0, std::string("missing key '") + name + "'");
  return n;
}

// Calibration values are finite: a NaN passes every comparison that would
// otherwise catch it, and fails much later with no file named.
double number(const YAML::Node& n, const fs::path& file, const std::string& what) {
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError::at(file, line_of(n), what + ": expected a number");
  }
  if (!std::isfinite(v)) throw InputError::at(file, line_of(n), what + ": expected a finite number, got " + n.Scalar());
  return v;
}

std::vector<double> numbers(const YAML::Node& n, std::size_t count, const fs::path& file, const std::string& what) {
  if (!n.IsSequence() || (count > 0 && n.size() != count))
    throw InputError::at(file, line_of(n),
                         what + ": expected a list of " + (count ? std::to_string(count) + " " : "") + "numbers");
  std::vector<double> v;
  for (const auto& e : n) v.push_back(number(e, file, what));
  return v;
}

Eigen::Isometry3d transform(const YAML::Node& root, const fs::path& file) {
  const YAML::Node t = key(root, "T_BS", file);
  const std::vector<double> d = numbers(key(t, "data", file), 16, file, "T_BS.data");
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) m(i / 4, i % 4) = d[i];
  return rigid_transform(m, file, line_of(t), "T_BS");
}

std::string list(const std::vector<double>& v) {
  std::ostringstream s;
  s << std::setprecision(17) << "[";
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

std::string transform_block(const Eigen::Isometry3d& T) {
  std::ostringstream s;
  s << std::setprecision(17) << "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int i = 0; i < 16; ++i) s << (i ? (i % 4 ? ", " : ",\n         ") : "") << T.matrix()(i / 4, i % 4);
  s << "]\n";
  return s.str();
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw InputError::at(file, 0, "cannot write");
}

}  // namespace

Eigen::Isometry3d rigid_transform(const Eigen::Matrix4d& m, const fs::path& file, int line, const std::string& name) {
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!m.allFinite()) throw InputError::at(file, line, name + ": expected finite numbers");
  if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0)
    throw InputError::at(file, line, name + " rotation is not a rotation");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw InputError::at(file, line, name + " last row must be 0 0 0 1");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = m;
  return T;
}

void check_intrinsics(const PinholeCamera& c, const fs::path& file, int line, const std::string& what) {
  const std::string camera = what.empty() ? "" : what + ": ";
  if (!(c.width >= 1 && c.height >= 1)) throw InputError::at(file, line, camera + "the resolution must be positive");
  if (!(c.fu > 0 && c.fv > 0)) throw InputError::at(file, line, camera + "focal lengths must be positive");
  if (!(c.cu >= 0 && c.cu <= c.width && c.cv >= 0 && c.cv <= c.height))
    throw InputError::at(file, line,
                         camera + "the principal point (cu, cv) must lie inside the " + std::to_string(c.width) + "x" +
                             std::to_string(c.height) + " image");
}

PinholeCamera read_camera(const fs::path& file) {
  return guarded(file, [&] {
    const YAML::Node n = load(file);
    PinholeCamera c;
    c.T_BS = transform(n, file);
    if (n["rate_hz"]) c.rate_hz = number(n["rate_hz"], file, "rate_hz");
    const auto res = numbers(key(n, "resolution", file), 2, file, "resolution");
    for (double v : res)
      if (!(v >= 1 && v <= 65536 && v == std::floor(v)))
        throw InputError::at(file, line_of(n["resolution"]), "resolution must be two whole numbers of pixels, 1 to 65536");
    c.width = static_cast<int>(res[0]);
    c.height = static_cast<int>(res[1]);
    if (n["camera_model"] && n["camera_model"].as<std::string>() != "pinhole")
      throw InputError::at(file, line_of(n["camera_model"]), "only camera_model: pinhole is supported");
    const auto k = numbers(key(n, "intrinsics", file), 4, file, "intrinsics");
    c.fu = k[0], c.fv = k[1], c.cu = k[2], c.cv = k[3];
    check_intrinsics(c, file, line_of(n["intrinsics"]));
    if (n["distortion_model"]) {
      const std::string model = n["distortion_model"].as<std::string>();
      if (model == "equidistant") c.distortion_model = DistortionModel::equidistant;
      else if (model != "radial-tangential")
        throw InputError::at(file, line_of(n["distortion_model"]),
                             "distortion_model '" + model + "': radial-tangential or equidistant");
    }
    if (n["distortion_coefficients"]) {
      const auto d = numbers(n["distortion_coefficients"], 4, file, "distortion_coefficients");
      for (int i = 0; i < 4; ++i) c.distortion[i] = d[i];
    }
    return c;
  });
}

ImuSensor read_imu(const fs::path& file) {
  return guarded(file, [&] {
    const YAML::Node n = load(file);
    ImuSensor s;
    s.T_BS = transform(n, file);
    if (n["rate_hz"]) s.rate_hz = number(n["rate_hz"], file, "rate_hz");
    auto opt = [&](const char* name, double& v) {
      if (n[name]) v = number(n[name], file, name);
    };
    opt("gyroscope_noise_density", s.gyroscope_noise_density);
    opt("gyroscope_random_walk", s.gyroscope_random_walk);
    opt("accelerometer_noise_density", s.accelerometer_noise_density);
    opt("accelerometer_random_walk", s.accelerometer_random_walk);
    return s;
  });
}

SonarRing read_sonar(const fs::path& file) {
  return guarded(file, [&] {
    const YAML::Node n = load(file);
    SonarRing r;
    const double listed = number(key(n, "count", file), file, "count");
    if (!(listed >= 1 && listed <= 256 && listed == std::floor(listed)))
      throw InputError::at(file, line_of(n["count"]), "count must be a whole number of sonars, 1 to 256");
    const int count = static_cast<int>(listed);
    r.yaw_deg = numbers(key(n, "yaw_deg", file), 0, file, "yaw_deg");
    if (count <= 0 || static_cast<int>(r.yaw_deg.size()) != count)
      throw InputError::at(file, line_of(n["yaw_deg"]), "yaw_deg must list 'count' angles");
    r.ring_radius = number(key(n, "ring_radius", file), file, "ring_radius");
    r.height = number(key(n, "height", file), file, "height");
    r.max_range = number(key(n, "max_range", file), file, "max_range");
    if (n["rate_hz"]) r.rate_hz = number(n["rate_hz"], file, "rate_hz");
    if (!(r.max_range > 0)) throw InputError::at(file, line_of(n["max_range"]), "max_range must be positive");
    return r;
  });
}

Volume read_volume(const fs::path& file) {
  return guarded(file, [&] {
    const YAML::Node n = load(file);
    Volume v;
    v.x_min = number(key(n, "x_min", file), file, "x_min");
    v.x_max = number(key(n, "x_max", file), file, "x_max");
    v.y_min = number(key(n, "y_min", file), file, "y_min");
    v.y_max = number(key(n, "y_max", file), file, "y_max");
    v.z_min = number(key(n, "z_min", file), file, "z_min");
    v.z_max = number(key(n, "z_max", file), file, "z_max");
    if (!(v.x_min < v.x_max && v.y_min < v.y_max && v.z_min < v.z_max))
      throw InputError::at(file, 0, "volume needs x_min < x_max, y_min < y_max and z_min < z_max");
    return v;
  });
}

void write_camera(const fs::path& file, const PinholeCamera& c, const std::string& comment) {
  std::ostringstream s;
  s << "%YAML:1.0\nsensor_type: camera\ncomment: " << comment << "\n\n"
    << transform_block(c.T_BS) << "\nrate_hz: " << c.rate_hz << "\nresolution: [" << c.width << ", " << c.height
    << "]\ncamera_model: pinhole\nintrinsics: " << list({c.fu, c.fv, c.cu, c.cv})
    << " #fu, fv, cu, cv\ndistortion_model: "
    << (c.distortion_model == DistortionModel::equidistant ? "equidistant" : "radial-tangential") << "\ndistortion_coefficients: "
    << list({c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3]}) << "\n";
  write_text(file, s.str());
}

void write_imu(const fs::path& file, const ImuSensor& imu) {
  std::ostringstream s;
  s << std::setprecision(17) << "%YAML:1.0\nsensor_type: imu\ncomment: thinobs synthetic IMU\n\n"
    << transform_block(imu.T_BS) << "rate_hz: " << imu.rate_hz << "\n\n"
    << "gyroscope_noise_density: " << imu.gyroscope_noise_density << "     # [ rad / s / sqrt(Hz) ]\n"
    << "gyroscope_random_walk: " << imu.gyroscope_random_walk << "       # [ rad / s^2 / sqrt(Hz) ]\n"
    << "accelerometer_noise_density: " << imu.accelerometer_noise_density << "  # [ m / s^2 / sqrt(Hz) ]\n"
    << "accelerometer_random_walk: " << imu.accelerometer_random_walk << "    # [ m / s^3 / sqrt(Hz) ]\n";
  write_text(file, s.str());
}

void write_sonar(const fs::path& file, const SonarRing& r) {
  std::ostringstream s;
  s << std::setprecision(17) << "%YAML:1.0\nsensor_type: sonar_ring\ncount: " << r.count()
    << "\nyaw_deg: " << list(r.yaw_deg) << "  # REP-103, counter-clockwise, 0 = ahead\nring_radius: " << r.ring_radius
    << "\nheight: " << r.height << "\nmax_range: " << r.max_range << "\nrate_hz: " << r.rate_hz << "\n";
  write_text(file, s.str());
}

void write_volume(const fs::path& file, const Volume& v) {
  std::ostringstream s;
  s << std::setprecision(17) << "%YAML:1.0\n# obstacle volume S in the left camera frame [m] (x right, y down, z forward)\n"
    << "x_min: " << v.x_min << "\nx_max: " << v.x_max << "\ny_min: " << v.y_min << "\ny_max: " << v.y_max
    << "\nz_min: " << v.z_min << "\nz_max: " << v.z_max << "\n";
  write_text(file, s.str());
}

}  // namespace thinobs::yaml
