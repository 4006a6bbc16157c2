#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "host/io/csv.hpp"
#include "host/io/pfm.hpp"
#include "tools/baseline/sgbm.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/import_middlebury.hpp"

using namespace thinobs;
namespace fs = std::filesystem;

TEST(Sgbm, DisparityScaleAndResultsFolderAreRight) {
  const fs::path seq_dir = test::generated("corridor", 4);
  const Sequence seq = Sequence::open(seq_dir);
  const fs::path out = test::scratch("sgbm_run");
  baseline::SgbmOptions o;
  o.overlay = true;
  EXPECT_EQ(baseline::run_sgbm(seq, out, o), 4);
  const auto frames = csv::read_result_frames(out / "frames.csv", stderr_reporter());
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "overlay" / (std::to_string(frames[0].t) + ".png")));
  const auto j = eval::to_json(eval::evaluate_run(seq_dir, out));
  // SGBM on textured walls and floor: most background pixels within a pixel.
  EXPECT_LT(j["depth"]["background"]["median"].get<double>(), 0.5);
  EXPECT_GT(j["depth"]["background"]["lt1"].get<double>(), 0.6);
  EXPECT_GT(j["depth"]["background"]["count"].get<int>(), 4 * 320 * 240 / 3);
  EXPECT_EQ(baseline::make_sgbm(640, false)->getNumDisparities(), 64);
  EXPECT_EQ(baseline::make_sgbm(1280, true)->getNumDisparities(), 128);
}

TEST(Sgbm, SonarAlarmFiresBeforeTheWhiteWall) {
  const fs::path seq_dir = test::generated("white_wall", 0);
  const Sequence seq = Sequence::open(seq_dir);
  const fs::path out = test::scratch("sgbm_wall");
  baseline::run_sgbm(seq, out, {});
  const auto frames = csv::read_result_frames(out / "frames.csv", stderr_reporter());
  ASSERT_EQ(frames.size(), seq.frame_count());
  EXPECT_FALSE(frames.front().sonar_alarm) << "the wall starts beyond z_max";
  EXPECT_TRUE(frames.back().sonar_alarm) << "and ends inside S";
}

TEST(Sgbm, MiddleburyImportScoresDepth) {
  const fs::path seq_dir = test::scratch("middlebury");
  import_middlebury(find_middlebury(test::data_dir() / "middlebury-aloe"), seq_dir);
  const Sequence seq = Sequence::open(seq_dir);
  EXPECT_TRUE(seq.rectifier().pass_through());
  EXPECT_EQ(seq.frame_count(), 1u);
  EXPECT_NEAR(seq.geometry().baseline, 0.16, 1e-12);
  const fs::path out = test::scratch("middlebury_sgbm");
  baseline::run_sgbm(seq, out, {});
  const auto j = eval::to_json(eval::evaluate_run(seq_dir, out));
  EXPECT_EQ(j["depth"]["obstacle"]["count"].get<int>(), 0);
  EXPECT_GT(j["depth"]["background"]["lt3"].get<double>(), 0.7) << "SGBM does well on Aloe";
  EXPECT_TRUE(j["alarms"]["hit_rate"].is_null()) << "a single pair has no alarm ground truth";
}
