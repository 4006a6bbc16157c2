#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "host/io/sensor_yaml.hpp"

using namespace thinobs;

namespace {
std::string error_of(const std::filesystem::path& file, const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << file << " was accepted";
  return "";
}
}  // namespace

TEST(SensorYaml, ReadsEurocCamera) {
  const PinholeCamera c = yaml::read_camera(test::data_dir() / "euroc-v1-01-excerpt/mav0/cam0/sensor.yaml");
  EXPECT_EQ(c.width, 752);
  EXPECT_EQ(c.height, 480);
  EXPECT_DOUBLE_EQ(c.fu, 458.654);
  EXPECT_DOUBLE_EQ(c.cv, 248.375);
  EXPECT_DOUBLE_EQ(c.distortion[0], -0.28340811);
  EXPECT_DOUBLE_EQ(c.T_BS.translation().x(), -0.0216401454975);
  EXPECT_DOUBLE_EQ(c.rate_hz, 20);
}

TEST(SensorYaml, ReadsEurocImu) {
  const ImuSensor s = yaml::read_imu(test::data_dir() / "euroc-v1-01-excerpt/mav0/imu0/sensor.yaml");
  EXPECT_DOUBLE_EQ(s.rate_hz, 200);
  EXPECT_DOUBLE_EQ(s.gyroscope_noise_density, 1.6968e-04);
  EXPECT_TRUE(s.T_BS.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(SensorYaml, WrittenFilesReadBackTheSame) {
  const auto dir = test::scratch("yaml_roundtrip");
  PinholeCamera c;
  c.width = 640, c.height = 480, c.fu = 500.5, c.fv = 501.25, c.cu = 319.5, c.cv = 239.5, c.rate_hz = 20;
  c.distortion = {0.1, -0.01, 1e-4, 2e-5};
  c.T_BS.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  c.T_BS.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  yaml::write_camera(dir / "cam.yaml", c, "test");
  const PinholeCamera r = yaml::read_camera(dir / "cam.yaml");
  EXPECT_EQ(r.width, 640);
  EXPECT_EQ(r.fv, 501.25);
  EXPECT_EQ(r.distortion[3], 2e-5);
  EXPECT_TRUE(r.T_BS.isApprox(c.T_BS, 1e-15));

  SonarRing ring;
  ring.yaw_deg = {0, 40, 80};
  ring.ring_radius = 0.2, ring.height = 0.4, ring.max_range = 5, ring.rate_hz = 9;
  yaml::write_sonar(dir / "sonar.yaml", ring);
  const SonarRing rr = yaml::read_sonar(dir / "sonar.yaml");
  EXPECT_EQ(rr.yaw_deg, ring.yaw_deg);
  EXPECT_EQ(rr.max_range, 5);

  const Volume v{-0.3, 0.3, -0.45, 0.27, 0.25, 1.5};
  yaml::write_volume(dir / "volume.yaml", v);
  const Volume vr = yaml::read_volume(dir / "volume.yaml");
  EXPECT_EQ(vr.y_max, 0.27);
  EXPECT_EQ(vr.z_max, 1.5);
}

TEST(SensorYaml, MalformedYamlNamesFileAndLine) {
  const auto dir = test::scratch("yaml_bad");
  test::write_file(dir / "sensor.yaml", "%YAML:1.0\nsensor_type: camera\nT_BS:\n  data: [1, 0, 0\nrate_hz: 20\n");
  const std::string e = error_of(dir / "sensor.yaml", [&] { yaml::read_camera(dir / "sensor.yaml"); });
  EXPECT_NE(e.find("sensor.yaml:"), std::string::npos) << e;
}

TEST(SensorYaml, WrongValuesAreNamed) {
  const auto dir = test::scratch("yaml_values");
  const std::string tbs = "T_BS:\n  cols: 4\n  rows: 4\n  data: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n";
  test::write_file(dir / "short.yaml", tbs + "resolution: [752, 480]\nintrinsics: [458, 457, 367]\n");
  EXPECT_NE(error_of(dir / "short.yaml", [&] { yaml::read_camera(dir / "short.yaml"); }).find("short.yaml:6"),
            std::string::npos);
  test::write_file(dir / "text.yaml", tbs + "resolution: [752, 480]\nintrinsics: [458, abc, 367, 248]\n");
  EXPECT_NE(error_of(dir / "text.yaml", [&] { yaml::read_camera(dir / "text.yaml"); }).find("text.yaml:6"),
            std::string::npos);
  test::write_file(dir / "nokey.yaml", tbs + "intrinsics: [458, 457, 367, 248]\n");
  EXPECT_NE(error_of(dir / "nokey.yaml", [&] { yaml::read_camera(dir / "nokey.yaml"); }).find("resolution"),
            std::string::npos);
  test::write_file(dir / "rot.yaml", "T_BS:\n  data: [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\nresolution: [1, 1]\n");
  EXPECT_NE(error_of(dir / "rot.yaml", [&] { yaml::read_camera(dir / "rot.yaml"); }).find("not a rotation"),
            std::string::npos);
  test::write_file(dir / "volume.yaml", "x_min: 1\nx_max: 0\ny_min: 0\ny_max: 1\nz_min: 0\nz_max: 1\n");
  EXPECT_NE(error_of(dir / "volume.yaml", [&] { yaml::read_volume(dir / "volume.yaml"); }).find("volume.yaml"),
            std::string::npos);
}

// A hand-typed calibration's NaN or misplaced principal point stops the read,
// naming file:line, instead of a blind run or an OpenCV assertion.
TEST(SensorYaml, NonFiniteAndImplausibleValuesAreNamed) {
  const auto dir = test::scratch("yaml_plausible");
  const std::string tbs = "T_BS:\n  cols: 4\n  rows: 4\n  data: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n";
  const auto says = [&](const std::string& text, const std::string& message) {
    test::write_file(dir / "cam.yaml", text);
    const std::string e = error_of(dir / "cam.yaml", [&] { yaml::read_camera(dir / "cam.yaml"); });
    EXPECT_NE(e.find(message), std::string::npos) << e;
  };
  says(tbs + "resolution: [752, 480]\nintrinsics: [458, 457, .nan, 248]\n",
       "cam.yaml:6: intrinsics: expected a finite number, got .nan");
  says("T_BS:\n  cols: 4\n  rows: 4\n  data: [1,0,0,.nan, 0,1,0,0, 0,0,1,0, 0,0,0,1]\nresolution: [752, 480]\n"
       "intrinsics: [458, 457, 367, 248]\n",
       "cam.yaml:4: T_BS.data: expected a finite number, got .nan");
  says(tbs + "resolution: [752, 480]\nintrinsics: [458, 457, 3670, 248]\n",
       "cam.yaml:6: the principal point (cu, cv) must lie inside the 752x480 image");
  says(tbs + "resolution: [752, 480]\nintrinsics: [458, 457, 367, -248]\n", "principal point");
}

// What the fuzz targets found: yaml-cpp's own errors escaped the readers
// (naming no file), and a huge count was cast to int.
TEST(SensorYaml, AnUnexpectedStructureOrAHugeCountIsNamed) {
  const auto dir = test::scratch("yaml_structure");
  test::write_file(dir / "scalar.yaml", "T_BS: 5\nresolution: [752, 480]\nintrinsics: [458, 457, 367, 248]\n");
  EXPECT_NE(error_of(dir / "scalar.yaml", [&] { yaml::read_camera(dir / "scalar.yaml"); }).find("scalar.yaml:"),
            std::string::npos);
  test::write_file(dir / "model.yaml", "T_BS:\n  data: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\nresolution: [752, 480]\n"
                                       "camera_model: {a: 1}\nintrinsics: [458, 457, 367, 248]\n");
  EXPECT_NE(error_of(dir / "model.yaml", [&] { yaml::read_camera(dir / "model.yaml"); }).find("model.yaml:"),
            std::string::npos);
  test::write_file(dir / "sonar.yaml", "count: 8e11\nyaw_deg: [0]\nring_radius: 0.1\nheight: 0.3\nmax_range: 5\n");
  EXPECT_NE(error_of(dir / "sonar.yaml", [&] { yaml::read_sonar(dir / "sonar.yaml"); })
                .find("sonar.yaml:1: count must be a whole number of sonars"),
            std::string::npos);
}
