#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "fixtures.hpp"
#include "host/io/csv.hpp"
#include "tools/baseline/sgbm.hpp"
#include "tools/console.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/import_middlebury.hpp"
#include "tools/io/pfm.hpp"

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
  EXPECT_GT(j["depth"]["background"]["lt3"].get<double>(), 0.7) << "SGBM does well on Aloe";
  EXPECT_TRUE(j["alarms"]["hit_rate"].is_null()) << "a single pair has no alarm ground truth";
}

TEST(Sgbm, Middlebury2014ImportMarksTheThinStructures) {
  const fs::path src = test::data_dir() / "middlebury2014q-pipes";
  const MiddleburyImport found = find_middlebury(src);
  EXPECT_NEAR(found.focal_px, 989.886, 1e-9) << "from calib.txt";
  EXPECT_NEAR(found.baseline_m, 0.236922, 1e-9);
  const fs::path seq_dir = test::scratch("middlebury2014");
  import_middlebury(found, seq_dir);
  const Sequence seq = Sequence::open(seq_dir);
  EXPECT_TRUE(seq.rectifier().pass_through());
  ASSERT_EQ(seq.frame_count(), 1u);
  EXPECT_EQ(seq.geometry().width, 735);
  // The ground truth as the pair has it (PFM rows bottom to top), unknown where the mask says none.
  const cv::Mat1f gt = pfm::read(seq.gt_disparity_file(seq.timestamp(0)));
  const cv::Mat1f source = pfm::read(src / "disp0GT.pfm");
  const cv::Mat1b valid = cv::imread((src / "mask0nocc.png").string(), cv::IMREAD_GRAYSCALE);
  int checked = 0;
  for (int y = 0; y < gt.rows; y += 7)
    for (int x = 0; x < gt.cols; x += 7) {
      if (valid(y, x) == 0 || !std::isfinite(source(y, x))) {
        EXPECT_EQ(gt(y, x), 0.0f);
      } else {
        EXPECT_EQ(gt(y, x), source(y, x));
        ++checked;
      }
    }
  EXPECT_GT(checked, 3000);
  // The thin rod hanging from the ceiling on the right (x near 645) is a thin structure; the wall behind it is not.
  const cv::Mat1b mask = cv::imread(seq.gt_obstacle_file(seq.timestamp(0)).string(), cv::IMREAD_GRAYSCALE);
  EXPECT_GT(cv::countNonZero(mask(cv::Rect(635, 20, 20, 200))), 1000);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(330, 20, 120, 100))), 0);
  // SGBM recovers most of it (the pair's README: dense structured-light ground truth).
  const fs::path out = test::scratch("middlebury2014_sgbm");
  baseline::run_sgbm(seq, out, {});
  const auto j = eval::to_json(eval::evaluate_run(seq_dir, out));
  EXPECT_GT(j["completeness"]["3"].get<double>(), 0.5);
  EXPECT_GT(j["covered"].get<double>(), j["completeness"]["3"].get<double>());
}
