#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "host/config.hpp"

using namespace thinobs;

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
  const auto error_of = [&](const std::string& text) {
    test::write_file(dir / "bad.yaml", text);
    DetectorConfig c;
    try {
      load_config(dir / "bad.yaml", c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error_of("labels:\n  sigma_thh: 1\n").find("bad.yaml:2: unknown parameter labels.sigma_thh"), std::string::npos);
  EXPECT_NE(error_of("labels:\n  t_th: two\n").find("bad.yaml:2"), std::string::npos);
  EXPECT_NE(error_of("lables:\n  t_th: 2\n").find("bad.yaml:1"), std::string::npos);
  EXPECT_NE(error_of("mode: sideways\n").find("bad.yaml:1"), std::string::npos);
  EXPECT_NE(error_of("mode: mono\nbackend: cuda\n").find("bad.yaml:2: backend: simd, ref or opencl"), std::string::npos);
  EXPECT_NE(error_of("volume:\n  z_min: 2\n").find("z_min < z_max"), std::string::npos);
  EXPECT_NE(error_of("threshold:\n  min_gain: 0\n").find("threshold needs 0 < min_gain <= gain"), std::string::npos);
  EXPECT_NE(error_of("threshold:\n  gain: 0.05\n").find("min_gain <= gain"), std::string::npos);
  EXPECT_NE(error_of("mapping:\n  track_min_frames: -1\n").find("track_min_frames >= 0"), std::string::npos);
  EXPECT_NE(error_of("tracker:\n  gyro_bias_walk: -1\n").find("gyro_bias_walk >= 0"), std::string::npos);
  EXPECT_NE(error_of("tracker:\n  learn_gyro_bias: 2\n").find("learn_gyro_bias 0 or 1"), std::string::npos);
  EXPECT_NE(error_of("tracker:\n  gyro_rotation_sigma: 0\n").find("gyro_rotation_sigma > 0"), std::string::npos);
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
