#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host/estimation/edge_threshold.hpp"
#include "host/pipeline/backends.hpp"

using namespace thinobs;

TEST(EdgeThreshold, FixedWithoutATarget) {
  EdgeParams p;
  p.high_threshold = 9;
  EdgeThreshold t(p, {});
  t.update(1000000);
  EXPECT_EQ(t.params().high_threshold, 9);
}

TEST(EdgeThreshold, FollowsTheTargetEdgeCountOnAnImage) {
  // A real picture (the Middlebury Aloe view, reduced): the controller settles the count near the target.
  const cv::Mat full = cv::imread(std::string(THINOBS_TEST_DATA) + "/middlebury-aloe/aloeL.jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(full.empty());
  cv::Mat1b img;
  cv::resize(full, img, cv::Size(320, 277), 0, 0, cv::INTER_AREA);
  ThresholdControl c;
  c.target_edges = 3000;
  EdgeThreshold t(EdgeParams{}, c);
  auto backend = make_backend("ref");
  EdgeMap e;
  int count = 0;
  for (int frame = 0; frame < 25; ++frame) {
    backend->edges(img, edge_plan(t.params()), e);
    count = static_cast<int>(e.edges.size());
    t.update(count);
  }
  EXPECT_NEAR(count, 3000, 600);
  EXPECT_DOUBLE_EQ(t.params().low_threshold, 0.5 * t.params().high_threshold);
}

namespace {

// A scene whose edge count falls with the fourth power of the threshold
// (sensor noise just under it), scaled by `scene`: the count the controller sees.
int steep_count(const EdgeThreshold& t, double scene) {
  return static_cast<int>(std::lround(scene * 10000 * std::pow(10.0 / t.params().high_threshold, 4)));
}

// The default controller aiming at that scene's 10,000 edges from a threshold
// 30 % high, after 20 frames of it.
EdgeThreshold twenty_frames_of_the_steep_scene() {
  ThresholdControl c;
  c.target_edges = 10000;
  EdgeParams start;
  start.high_threshold = 13;
  EdgeThreshold t(start, c);
  for (int frame = 0; frame < 20; ++frame) t.update(steep_count(t, 1.0));
  return t;
}

}  // namespace

TEST(EdgeThreshold, SettlesWhereTheCountFallsSteeply) {
  // A fixed step of (count / target)^0.5 overshoots here by as much as it
  // corrects: the count would swing between two values for ever.
  EdgeThreshold t = twenty_frames_of_the_steep_scene();
  for (int frame = 0; frame < 5; ++frame) {
    EXPECT_NEAR(steep_count(t, 1.0), 10000, 200) << "frame " << frame;
    t.update(steep_count(t, 1.0));
  }
}

TEST(EdgeThreshold, FollowsAChangingSceneAfterSettling) {
  // Settled (its step small), then the scene doubles its edges at every
  // threshold: the step grows back, and the count returns within 10 % in a few frames.
  EdgeThreshold t = twenty_frames_of_the_steep_scene();
  int frames = 0;
  for (; frames < 10 && std::abs(steep_count(t, 2.0) - 10000) > 1000; ++frames) t.update(steep_count(t, 2.0));
  EXPECT_LE(frames, 5);
}
