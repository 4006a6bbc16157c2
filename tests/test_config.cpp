#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "host/pipeline/config.hpp"

using namespace thinobs;

namespace {

// What load_config says of `text` written to `file` ("accepted" when it takes it).
std::string load_error(const std::filesystem::path& file, const std::string& text) {
  test::write_file(file, text);
  DetectorConfig c;
  try {
    load_config(file, c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(Config, DefaultsWrittenOutReadBackTheSame) {
  const auto dir = test::scratch("config_roundtrip");
  DetectorConfig c;
  c.labels.depth_sigma_th = 0.0375;
  c.tracker.max_iterations = 7;
  test::write_file(dir / "all.yaml", config_yaml(c));
  DetectorConfig r;
  EXPECT_TRUE(load_config(dir / "all.yaml", r)) << "the full file names a volume";
  EXPECT_EQ(r.labels.depth_sigma_th, 0.0375);
  EXPECT_EQ(r.tracker.max_iterations, 7);
  EXPECT_EQ(config_yaml(r), config_yaml(c));
}

TEST(Config, ASubsetChangesOnlyItsKeys) {
  const auto dir = test::scratch("config_subset");
  test::write_file(dir / "some.yaml", "mode: stereo\nlabels:\n  alarm_edges: 40\nedges:\n  sigma0: 1.5\n");
  DetectorConfig c;
  EXPECT_FALSE(load_config(dir / "some.yaml", c));
  EXPECT_EQ(c.labels.alarm_edges, 40);
  EXPECT_EQ(c.edges.sigma0, 1.5);
  EXPECT_EQ(c.labels.t_th, DetectorConfig{}.labels.t_th);
}

TEST(Config, MistakesStopWithFileAndLine) {
  const auto dir = test::scratch("config_bad");
  const auto error_of = [&](const std::string& text) { return load_error(dir / "bad.yaml", text); };
  EXPECT_NE(error_of("labels:\n  sigma_thh: 1\n").find("bad.yaml:2: unknown parameter labels.sigma_thh"), std::string::npos);
  EXPECT_NE(error_of("labels:\n  t_th: two\n").find("bad.yaml:2"), std::string::npos);
  EXPECT_NE(error_of("lables:\n  t_th: 2\n").find("bad.yaml:1"), std::string::npos);
  EXPECT_NE(error_of("mode: sideways\n").find("bad.yaml:1"), std::string::npos);
  EXPECT_NE(error_of("mode: mono\nbackend: cuda\n").find("bad.yaml:2: backend: simd, ref or opencl"), std::string::npos);
  EXPECT_NE(error_of("volume:\n  z_min: 2\n").find("bad.yaml:2: volume.z_min (2) must be < volume.z_max (1.5)"),
            std::string::npos);
  EXPECT_NE(error_of("threshold:\n  min_gain: 0\n").find("bad.yaml:2: threshold.min_gain: 0 is not > 0"), std::string::npos);
  EXPECT_NE(error_of("threshold:\n  gain: 0.05\n").find("bad.yaml:2: threshold.min_gain (0.0625) must be <= threshold.gain (0.05)"),
            std::string::npos);
  EXPECT_NE(error_of("mapping:\n  track_min_frames: -1\n").find("mapping.track_min_frames: -1 is not >= 0"), std::string::npos);
  EXPECT_NE(error_of("tracker:\n  gyro_bias_walk: -1\n").find("tracker.gyro_bias_walk: -1 is not >= 0"), std::string::npos);
  EXPECT_NE(error_of("tracker:\n  learn_gyro_bias: 2\n").find("tracker.learn_gyro_bias: 2 is not in [0, 1]"), std::string::npos);
  EXPECT_NE(error_of("tracker:\n  gyro_rotation_sigma: 0\n").find("tracker.gyro_rotation_sigma: 0 is not > 0"), std::string::npos);
  EXPECT_NE(error_of("labels: [1, 2\n").find("bad.yaml:"), std::string::npos);
}

TEST(Config, TheBackendAndItsDeviceAreRead) {
  const auto dir = test::scratch("config_backend");
  test::write_file(dir / "cl.yaml", "backend: opencl\ndevice: \"0:0\"\n");
  DetectorConfig c;
  load_config(dir / "cl.yaml", c);
  EXPECT_EQ(c.backend, "opencl");
  EXPECT_EQ(c.opencl_device, "0:0");
  test::write_file(dir / "again.yaml", config_yaml(c));  // and written out so that it reads back
  DetectorConfig r;
  load_config(dir / "again.yaml", r);
  EXPECT_EQ(r.backend, "opencl");
  EXPECT_EQ(r.opencl_device, "0:0");
}

// Every value a hand-typed file easily carries that made the detector blind,
// wrong or crash stops before any work, naming file:line and the key.
TEST(Config, ValuesOutsideTheirDomainStopWithFileLineAndKey) {
  const auto dir = test::scratch("config_domain");
  const auto error_of = [&](const std::string& text) { return load_error(dir / "bad.yaml", text); };
  const auto says = [&](const std::string& text, const std::string& message) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find(message), std::string::npos) << text << " gave: " << e;
  };
  says("labels:\n  n_t: 0\n", "bad.yaml:2: labels.n_t: 0 is not in [1, 64]");  // a division by zero
  says("labels:\n  t_th: 2.7\n", "bad.yaml:2: labels.t_th: expected an integer");
  says("tracker:\n  search_radius_px: .nan\n", "bad.yaml:2: tracker.search_radius_px: .nan is not in (0, 64]");
  says("tracker:\n  search_radius_px: -3\n", "tracker.search_radius_px: -3 is not in (0, 64]");
  says("mapping:\n  stereo_sigma_px: -0.5\n", "mapping.stereo_sigma_px: -0.5 is not > 0");
  says("mapping:\n  temporal_sigma_px: .inf\n", "mapping.temporal_sigma_px: .inf is not > 0");
  says("threshold:\n  target_edges: -100\n", "threshold.target_edges: -100 is not >= 0");
  says("edges:\n  sigma0: 0\n", "edges.sigma0: 0 is not in [0.5, 5]");
  // Orders: the line is the key the file set.
  says("labels:\n  cnt_h: 100\n  cnt_l: 500\n", "bad.yaml:3: labels.cnt_l (500) must be <= labels.cnt_h (100)");
  says("mapping:\n  max_rho: 4\n  min_rho: 5\n", "bad.yaml:3: mapping.min_rho (5) must be < mapping.max_rho (4)");
  says("threshold:\n  min_high: 20\n  max_high: 10\n", "bad.yaml:3: threshold.min_high (20) must be <= threshold.max_high (10)");
  says("mapping:\n  temporal_long_frames: 2\n", "mapping.temporal_frames (4) must be <= mapping.temporal_long_frames (2)");
  says("mode: {a: 1}\n", "bad.yaml:1: unexpected YAML structure");
  says("mapping:\n  stereo_min_depth_m: 20\n", "bad.yaml:2: mapping.stereo_min_depth_m (20) must be <= volume.z_max (1.5)");
}

TEST(Config, DefaultsAreInsideTheirDomains) {
  const auto problem = config_problem(DetectorConfig{});
  EXPECT_FALSE(problem) << problem->what;
  // And the file `thinobs config` writes says each domain.
  EXPECT_NE(config_yaml(DetectorConfig{}).find("n_t: 4 "), std::string::npos);
  EXPECT_NE(config_yaml(DetectorConfig{}).find("(in [1, 64])"), std::string::npos);
}

TEST(Config, TheDetectorRefusesAConfigurationOutsideItsDomain) {
  DetectorConfig c;
  c.labels.n_t = 0;
  RectifiedGeometry g;
  g.width = 64, g.height = 48, g.fx = g.fy = 50, g.cx = 32, g.cy = 24, g.baseline = 0.1;
  try {
    Detector d(c, g);
    FAIL() << "accepted labels.n_t = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("configuration: labels.n_t: 0 is not in [1, 64]"), std::string::npos) << e.what();
  }
}

// A baseline in millimetres written as metres gave no alarm at all; it stops,
// and a rig really that wide says so in its configuration.
TEST(Config, ABaselineOutsideTheRigBoundsIsNamed) {
  DetectorConfig c;
  RectifiedGeometry g;
  g.width = 640, g.height = 480, g.fx = g.fy = 500, g.cx = 319.5, g.cy = 239.5, g.baseline = 60;
  const auto problem = rig_problem(c, g);
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("the stereo baseline is 60 m, outside rig.min_baseline_m .. rig.max_baseline_m (0.01 .. 2 m)"),
            std::string::npos)
      << *problem;
  EXPECT_THROW(Detector(c, g), std::invalid_argument);
  c.max_baseline_m = 100;
  EXPECT_FALSE(rig_problem(c, g));
  g.baseline = 0.005;
  EXPECT_TRUE(rig_problem(c, g));
  g.baseline = 0;
  EXPECT_NE(rig_problem(c, g)->find("no baseline"), std::string::npos);
}
