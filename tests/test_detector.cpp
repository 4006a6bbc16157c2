// The detector end to end on a generated sequence (stereo mode, ref backend).
#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "host/io/csv.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/run.hpp"

using namespace thinobs;
namespace fs = std::filesystem;

TEST(Detector, PoleGetsAccurateDepthsAndAnAlarmBeforeItIsReached) {
  // A 12 mm dark pole: vertical edges, which stereo and forward motion both see well.
  const fs::path seq_dir = test::scratch("det_pole_seq");
  synth::SynthOptions o;
  o.scene = "pole";
  o.seed = 14;
  o.width = 320, o.height = 240;
  o.variant.speed = 0.45;
  o.variant.thickness_mm = 12;
  o.variant.contrast = synth::Contrast::dark;
  synth::write_sequence(o, seq_dir);
  const Sequence seq = Sequence::open(seq_dir);
  const fs::path out = test::scratch("det_pole_run");
  EXPECT_EQ(cli::run_detector(seq, out, {}), static_cast<int>(seq.frame_count()));
  const auto j = eval::to_json(eval::evaluate_run(seq_dir, out));
  EXPECT_GT(j["completeness"]["3"].get<double>(), 0.5) << j.dump();
  EXPECT_LT(j["depth"]["obstacle"]["median"].get<double>(), 1.0);
  EXPECT_LT(j["depth"]["background"]["median"].get<double>(), 1.5);
  EXPECT_EQ(j["alarms"]["collisions"].get<int>(), 0);
  EXPECT_GT(j["labels"]["precision"].get<double>(), 0.8);
  // The alarm comes while the pole is still ahead, beyond the volume's near end.
  ASSERT_FALSE(j["alarms"]["first_alarm_m"].is_null());
  EXPECT_GT(j["alarms"]["first_alarm_m"].get<double>(), seq.volume()->z_min);
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST(Detector, RefusesWhatItCannotDo) {
  RectifiedGeometry mono;
  mono.width = 64, mono.height = 48, mono.fx = mono.fy = 50, mono.cx = 31.5, mono.cy = 23.5;
  EXPECT_THROW(Detector(DetectorConfig{}, mono), std::invalid_argument) << "stereo mode without a baseline";
  DetectorConfig m;
  m.mode = Mode::mono;
  mono.baseline = 0.1;
  EXPECT_THROW(Detector(m, mono), std::invalid_argument) << "mono mode is not there yet";
}
