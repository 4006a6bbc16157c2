#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fixtures.hpp"
#include "host/io/sequence.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/eval/thin_structures.hpp"
#include "tools/io/pfm.hpp"
#include "tools/io/results.hpp"

using namespace thinobs;
using namespace thinobs::eval;
namespace fs = std::filesystem;

namespace {

const float kNone = std::numeric_limits<float>::quiet_NaN();

// 20x10 frame: background at disparity 10, a wire on rows 4-5, x 2..17, at disparity 20.
FrameInput wire_frame() {
  FrameInput in;
  in.gt_disparity = cv::Mat1f(10, 20, 10.0f);
  in.gt_obstacle = cv::Mat1b(10, 20, uchar(0));
  for (int x = 2; x <= 17; ++x)
    for (int y = 4; y <= 5; ++y) {
      in.gt_obstacle(y, x) = 255;
      in.gt_disparity(y, x) = 20.0f;
    }
  in.disparity = cv::Mat1f(10, 20, kNone);
  return in;
}

RectifiedGeometry geometry() {
  RectifiedGeometry g;
  g.width = 20, g.height = 10, g.fx = g.fy = 100, g.cx = 9.5, g.cy = 4.5, g.baseline = 0.1;
  return g;
}
// With B f = 10: disparity 20 is 0.5 m, disparity 10 is 1 m; S holds z in [0.25, 0.75].
const Volume kVolume{-1, 1, -1, 1, 0.25, 0.75};

std::size_t tau_index(double tau) {
  const auto& t = tau1_sweep();
  return std::find(t.begin(), t.end(), tau) - t.begin();
}

}  // namespace

TEST(Eval, PixelAtExactlyTau0IsNotNearTheObstacle) {
  FrameInput in = wire_frame();
  in.disparity(7, 5) = 20.0f;  // 2 px below the wire's lower row: dist = 2
  in.disparity(6, 8) = 20.5f;  // 1 px below: near, error 0.5
  Accumulator acc;
  score_frame(in, geometry(), kVolume, acc);
  const std::size_t k = tau_index(0.25), k1 = tau_index(1);
  EXPECT_EQ(acc.fp[k], 1u) << "dist == tau0 is not < tau0: the exact match is a false positive";
  EXPECT_EQ(acc.fn[k], 1u) << "error 0.5 is not < 0.25";
  EXPECT_EQ(acc.tp[k1], 1u);
  EXPECT_EQ(acc.fp[k1], 1u);
  EXPECT_EQ(acc.tn[k], 0u);
  // Depth: both are within 2 px of E, so both are obstacle pixels for section 3.
  EXPECT_EQ(acc.obstacle.count(), 2u);
  EXPECT_EQ(acc.background.count(), 0u);
  EXPECT_DOUBLE_EQ(*acc.obstacle.share_below(1), 1.0);
  // Completeness: E pixels within 2 px of a prediction with error < tau.
  EXPECT_EQ(acc.edge_pixels, 32u);
  EXPECT_GT(acc.covered[completeness_taus().size() - 1], 0u);
}

TEST(Eval, CompletenessCountsEdgePixelsWithinTwoPixelsOfAGoodPrediction) {
  FrameInput in = wire_frame();
  in.disparity(3, 5) = 20.5f;  // above the wire: (5,4) at 1 px, (4,4), (6,4) at 1.41, (5,5) at 2; (3,4) is at 2.24
  Accumulator acc;
  score_frame(in, geometry(), kVolume, acc);
  const auto& taus = completeness_taus();
  ASSERT_EQ(taus[0], 0.5);
  EXPECT_EQ(acc.covered[0], 0u) << "error 0.5 is not < 0.5";
  EXPECT_EQ(acc.covered[1], 4u);
  EXPECT_EQ(acc.edge_pixels, 32u);
  const auto j = to_json(acc, {}, false);
  EXPECT_DOUBLE_EQ(j["completeness"]["1"].get<double>(), 4.0 / 32);
}

TEST(Eval, EmptyPredictionScoresNothingAndSaysSo) {
  FrameInput in = wire_frame();
  Accumulator acc;
  score_frame(in, geometry(), kVolume, acc);
  EXPECT_EQ(acc.frames_scored, 1);
  for (std::size_t k = 0; k < acc.tp.size(); ++k) EXPECT_EQ(acc.tp[k] + acc.fp[k] + acc.fn[k] + acc.tn[k], 0u);
  const auto j = to_json(acc, {}, false);
  EXPECT_TRUE(j["aucpr"].is_null());
  EXPECT_TRUE(j["pr"][0]["precision"].is_null());
  EXPECT_TRUE(j["pr"].back()["tau1"].is_null()) << "the sweep ends with infinity, written null";
  EXPECT_EQ(j["completeness"]["10"].get<double>(), 0.0);
  EXPECT_TRUE(j["depth"]["obstacle"]["median"].is_null());
  EXPECT_EQ(j["labels"]["recall"].get<double>(), 0.0) << "the wire is in S and nothing labelled it";
  EXPECT_TRUE(j["labels"]["precision"].is_null());
  EXPECT_TRUE(j["alarms"]["hit_rate"].is_null());
}

TEST(Eval, FrameWithoutObstacleCountsOnlyTrueNegativesAndBackground) {
  FrameInput in;
  in.gt_disparity = cv::Mat1f(10, 20, 10.0f);
  in.gt_obstacle = cv::Mat1b(10, 20, uchar(0));
  in.disparity = cv::Mat1f(10, 20, 10.5f);
  in.disparity(0, 0) = kNone;
  Accumulator acc;
  score_frame(in, geometry(), kVolume, acc);
  const std::size_t inf = tau1_sweep().size() - 1;
  EXPECT_EQ(acc.tn[inf], 199u) << "no E: s is infinite, even tau1 = inf does not match";
  EXPECT_EQ(acc.fp[inf], 0u);
  EXPECT_EQ(acc.edge_pixels, 0u);
  EXPECT_EQ(acc.background.count(), 199u);
  EXPECT_NEAR(*acc.background.median(), 0.5, 1.0 / 256);
  EXPECT_DOUBLE_EQ(*acc.background.share_below(1), 1.0);
  const auto j = to_json(acc, {}, false);
  EXPECT_TRUE(j["completeness"]["1"].is_null());
  EXPECT_TRUE(j["aucpr"].is_null());
}

TEST(Eval, BackgroundErrorTakesTheBestNonObstacleNeighbour) {
  FrameInput in = wire_frame();
  in.gt_disparity(0, 1) = 12.0f;
  in.disparity(0, 0) = 12.25f;  // neighbours: 10, 10, 10 and 12 -> 0.25
  in.disparity(9, 19) = 30.0f;  // far from the wire, error 20
  Accumulator acc;
  score_frame(in, geometry(), kVolume, acc);
  ASSERT_EQ(acc.background.count(), 2u);
  EXPECT_DOUBLE_EQ(*acc.background.share_below(1), 0.5);
  EXPECT_DOUBLE_EQ(*acc.background.share_below(3), 0.5);
  // PR, far pixels: s is the distance to the nearest disparity of E (20): 7.75 and 10.
  EXPECT_EQ(acc.tn[tau_index(6)], 2u);
  EXPECT_EQ(acc.fp[tau_index(8)], 1u);
  EXPECT_EQ(acc.fp[tau_index(12)], 2u);
}

TEST(Eval, LabelsAreScoredAgainstTheVolume) {
  FrameInput in = wire_frame();
  in.labels = cv::Mat1b(10, 20, uchar(0));
  for (int x = 2; x <= 9; ++x) in.labels(5, x) = 255;  // half the wire
  in.labels(0, 0) = 255;                                  // background at 1 m: outside S + 0.10
  Accumulator acc;
  score_frame(in, geometry(), kVolume, acc);
  EXPECT_EQ(acc.volume_pixels, 32u);
  // Labels on row 5, x 2..9. Within 2 px: on row 5 the wire pixels x 2..11 (10),
  // on row 4 (dy = 1, so |dx| <= 1) x 2..10 (9).
  EXPECT_EQ(acc.volume_recalled, 19u);
  EXPECT_EQ(acc.label_pixels, 9u);
  EXPECT_EQ(acc.label_correct, 8u);
}

TEST(Eval, AucprFollowsTheTrapezoidsAndTheFlatStart) {
  Accumulator acc;
  const std::size_t n = tau1_sweep().size();
  // Recall rises 0.2, 0.4, ... capped at 1; precision 1.0 then 0.5 from the third point on.
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint64_t tp = std::min<std::uint64_t>(10, 2 * (k + 1));
    acc.tp[k] = tp;
    acc.fn[k] = 10 - tp;
    acc.fp[k] = k < 2 ? 0 : tp;
  }
  const PrCurve c = pr_curve(acc);
  // Flat 0.2 * 1.0, then (0.4-0.2) * 1.0, then (0.6-0.4) * 0.75, then 0.4 * 0.5; the rest is at recall 1.
  EXPECT_NEAR(*c.aucpr, 0.2 + 0.2 + 0.15 + 0.2, 1e-12);
  EXPECT_NEAR((*c.recall_range)[0], 0.2, 1e-12);
  EXPECT_NEAR((*c.recall_range)[1], 1.0, 1e-12);
}

TEST(Eval, AlarmsFollowSectionFive) {
  const Volume v{-0.3, 0.3, -0.45, 0.27, 0.25, 1.5};
  std::vector<GroundTruthFrame> gt;
  // 0-2: empty corridor (nearest 3 m); 3-4: something near, not quiet; 5-12: obstacle in S approaching to 0.4 m.
  for (int i = 0; i < 13; ++i) {
    GroundTruthFrame f;
    f.t = i;
    f.nearest_anything_m = i < 3 ? 3.0 : 1.6;
    f.nearest_obstacle_m = i < 3 ? kNaN : 2.0 - 0.15 * (i - 3);
    f.obstacle_in_volume = i >= 5;
    f.anything_in_volume = f.obstacle_in_volume;
    gt.push_back(f);
  }
  std::vector<ResultFrame> run;
  for (int i = 0; i < 13; ++i) {
    ResultFrame r;
    r.t = i;
    r.alarm = i == 1 || i >= 9;  // one false alarm, then alarms from frame 9
    if (i != 11) run.push_back(r);  // frame 11 is missing: no alarm
  }
  const AlarmScore a = score_alarms(gt, run, v);
  EXPECT_EQ(a.quiet_frames, 3u);
  EXPECT_EQ(a.false_alarms, 1u);
  EXPECT_EQ(a.hit_frames, 5u) << "frames 8-12: the run's first 3 frames are not counted";
  EXPECT_EQ(a.hits, 3u) << "9, 10, 12";
  EXPECT_DOUBLE_EQ(*a.first_alarm_m, 2.0 - 0.15 * 6) << "frame 9";
  EXPECT_EQ(a.collisions, 0);

  for (auto& r : run) r.alarm = false;
  EXPECT_EQ(score_alarms(gt, run, v).collisions, 1) << "the run reaches the end without an alarm";
  EXPECT_FALSE(score_alarms(gt, run, v).first_alarm_m);
  // A run that ends before the sequence does, without coming closer than z_min, is no collision.
  auto gt2 = gt;
  gt2.back().obstacle_in_volume = false;
  EXPECT_EQ(score_alarms(gt2, run, v).collisions, 0);
  gt2[11].nearest_obstacle_m = 0.2;  // below z_min
  EXPECT_EQ(score_alarms(gt2, run, v).collisions, 1);

  const AlarmScore pooled = pool({a, score_alarms(gt, run, v)});
  EXPECT_EQ(pooled.collisions, 1);
  EXPECT_EQ(pooled.hit_frames, 10u);
  EXPECT_DOUBLE_EQ(*pooled.first_alarm_m, *a.first_alarm_m) << "the median over the sequences that have one";
}

TEST(Eval, GroundTruthScoredAgainstItselfIsPerfect) {
  const fs::path seq_dir = test::generated("cable", 0, 320, 240, 8);
  const Sequence seq = Sequence::open(seq_dir);
  const fs::path run = test::scratch("gt_run");
  {
    ResultsWriter w(run);
    for (std::size_t i = 0; i < seq.frame_count(); ++i) {
      const Timestamp t = seq.timestamp(i);
      const cv::Mat1f gt = pfm::read(seq.gt_disparity_file(t));
      const cv::Mat1b mask = cv::imread(seq.gt_obstacle_file(t).string(), cv::IMREAD_GRAYSCALE);
      cv::Mat1f disp(gt.size(), kNone);
      cv::Mat1b labels(gt.size(), uchar(0));
      // Disparity on the obstacle's boundary pixels (E) only: an interior pixel more
      // than tau0 from E would count as a false positive by the paper's protocol.
      cv::Mat1b eroded;
      cv::erode(mask, eroded, cv::Mat::ones(3, 3, CV_8U), {-1, -1}, 1, cv::BORDER_REPLICATE);
      for (int y = 0; y < gt.rows; ++y)
        for (int x = 0; x < gt.cols; ++x)
          if (mask(y, x) && gt(y, x) > 0) {
            if (!eroded(y, x)) disp(y, x) = gt(y, x);
            const auto& g = seq.geometry();
            if (seq.volume()->contains(g.back_project(x, y, g.disparity_to_depth(gt(y, x))))) labels(y, x) = 255;
          }
      ResultFrame r;
      r.t = t;
      r.alarm = r.vision_alarm = seq.gt_frames()[i].obstacle_in_volume;
      w.write(r, disp, disp, labels, {});
    }
  }
  const SequenceScore s = evaluate_run(seq_dir, run);
  const auto j = to_json(s);
  EXPECT_EQ(j["frames_scored"].get<int>(), static_cast<int>(seq.frame_count()));
  EXPECT_DOUBLE_EQ(j["aucpr"].get<double>(), 1.0);
  for (const char* k : {"0.5", "1", "2", "3", "5", "10"}) EXPECT_DOUBLE_EQ(j["completeness"][k].get<double>(), 1.0) << k;
  EXPECT_NEAR(j["depth"]["obstacle"]["median"].get<double>(), 0.0, 1.0 / 256);
  EXPECT_DOUBLE_EQ(j["depth"]["obstacle"]["lt1"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["labels"]["recall"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["labels"]["precision"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["alarms"]["hit_rate"].get<double>(), 1.0);
  EXPECT_EQ(j["alarms"]["collisions"].get<int>(), 0);
  EXPECT_FALSE(j["alarms"]["first_alarm_m"].is_null());

  // The same run in a set of one pools to the same numbers, and the plot is written.
  const fs::path seqs = test::scratch("gt_set_seqs"), runs = test::scratch("gt_set_runs");
  fs::create_directory_symlink(seq_dir, seqs / "cable");
  fs::create_directory_symlink(run, runs / "cable");
  const auto js = to_json(evaluate_set(seqs, runs));
  EXPECT_EQ(js["set"]["aucpr"], j["aucpr"]);
  EXPECT_EQ(js["sequences"]["cable"]["completeness"], j["completeness"]);
  plot(runs / "curves.png", {{"gt", j}}, "test");
  EXPECT_FALSE(cv::imread((runs / "curves.png").string()).empty());
}

TEST(Eval, CoveredCountsEdgePixelsNearAPredictionAtAnyDepth) {
  FrameInput in = wire_frame();
  in.disparity(3, 5) = 35.0f;  // near the wire, 15 px off: covered, not complete
  Accumulator acc;
  score_frame(in, geometry(), kVolume, acc);
  EXPECT_EQ(acc.covered.back(), 0u) << "15 px is over every completeness tau";
  EXPECT_EQ(acc.covered_any, 4u);
  EXPECT_DOUBLE_EQ(to_json(acc, {}, false)["covered"].get<double>(), 4.0 / 32.0);
}

TEST(ThinStructures, ARodIsThinAWallsCornerIsNot) {
  // Background at 10 px; a vertical rod 6 px wide at 30 px; a large box at 30 px.
  cv::Mat1f d(80, 120, 10.0f);
  d(cv::Rect(20, 5, 6, 70)) = 30.0f;
  d(cv::Rect(60, 10, 50, 50)) = 30.0f;
  d(cv::Rect(40, 60, 3, 3)) = std::numeric_limits<float>::infinity();  // unknown: left alone
  const cv::Mat1b mask = thin_structure_mask(d);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(20, 10, 6, 60))), 360) << "the whole rod";
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(55, 5, 60, 60))), 0) << "the box and its corners";
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(0, 0, 18, 80))), 0) << "the background";
  // Wider than the rule allows: not thin.
  cv::Mat1f wide(80, 120, 10.0f);
  wide(cv::Rect(20, 5, 16, 70)) = 30.0f;
  EXPECT_EQ(cv::countNonZero(thin_structure_mask(wide)), 0);
  // A step smaller than the rule's: not standing out.
  cv::Mat1f flat(80, 120, 10.0f);
  flat(cv::Rect(20, 5, 6, 70)) = 11.0f;
  EXPECT_EQ(cv::countNonZero(thin_structure_mask(flat)), 0);
}

// A run whose files went missing (an unwritable folder, a copy cut short) is
// said to be so, not scored silently as a detector that saw nothing.
TEST(Eval, MissingResultFilesAreReported) {
  const fs::path seq_dir = test::generated("cable", 0, 320, 240, 8);
  const Sequence seq = Sequence::open(seq_dir);
  const fs::path run = test::scratch("missing_run");
  {
    ResultsWriter w(run);
    for (std::size_t i = 0; i < seq.frame_count(); ++i) {
      ResultFrame r;
      r.t = seq.timestamp(i);
      const cv::Mat1f none(240, 320, kNone);
      w.write(r, none, none, cv::Mat1b(240, 320, uchar(0)), {});  // every frame has its files
    }
  }
  std::vector<std::string> said;
  const auto collect = [&](Severity, const std::string& m) { said.push_back(m); };
  evaluate_run(seq_dir, run, collect);
  EXPECT_TRUE(said.empty()) << said.front();
  const fs::path gone = ResultFiles{run}.obstacle(seq.timestamp(3));
  fs::remove(gone);
  evaluate_run(seq_dir, run, collect);
  ASSERT_EQ(said.size(), 1u);
  EXPECT_NE(said[0].find("1 disparity or obstacle files of the " + std::to_string(seq.frame_count()) +
                         " frames with ground truth are missing"),
            std::string::npos)
      << said[0];
  EXPECT_NE(said[0].find(gone.string()), std::string::npos) << said[0];
}
