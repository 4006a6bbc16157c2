#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/imgcodecs.hpp>

#include "host/backend.hpp"
#include "host/edge_threshold.hpp"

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
