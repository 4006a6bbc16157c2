// Stage "distance" of the reference backend against hand answers and brute force (up to a radius).
#include <gtest/gtest.h>

#include <climits>
#include <random>

#include "host/pipeline/backends.hpp"

using namespace thinobs;

namespace {

EdgeMap edge_map(const cv::Mat1b& mask) {
  EdgeMap e;
  e.mask = mask;
  e.index = cv::Mat1i(mask.size(), -1);
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      if (mask(y, x)) {
        e.index(y, x) = static_cast<int>(e.edges.size());
        e.edges.push_back(edge_pixel(x, y, 1, 0));
      }
  return e;
}

}  // namespace

TEST(RefDistance, OneEdgeGivesSquaredDistancesToItUpToTheRadius) {
  cv::Mat1b m(7, 9, uchar(0));
  m(3, 2) = 255;
  DistanceField d;
  make_backend("ref")->distance(edge_map(m), {3}, d);
  for (int y = 0; y < 7; ++y)
    for (int x = 0; x < 9; ++x) {
      const int d2 = (x - 2) * (x - 2) + (y - 3) * (y - 3);
      EXPECT_EQ(d.squared(y, x), d2 <= 9 ? d2 : INT_MAX) << x << "," << y;
      EXPECT_EQ(d.nearest(y, x), d2 <= 9 ? 0 : -1) << x << "," << y;
    }
}

TEST(RefDistance, NoEdgeAndTinyImages) {
  DistanceField d;
  make_backend("ref")->distance(edge_map(cv::Mat1b(3, 7, uchar(0))), {}, d);
  EXPECT_EQ(d.squared(1, 1), INT_MAX);
  EXPECT_EQ(d.nearest(2, 6), -1);
  cv::Mat1b one(1, 1, uchar(255));
  make_backend("ref")->distance(edge_map(one), {}, d);
  EXPECT_EQ(d.squared(0, 0), 0);
  EXPECT_EQ(d.nearest(0, 0), 0);
}

TEST(RefDistance, TiesGoToTheLeftmostColumnThenTheUpperEdge) {
  cv::Mat1b m(9, 9, uchar(0));
  m(4, 2) = m(4, 6) = 255;  // (4, 4) is 2 px from both: the left one
  m(0, 8) = m(8, 8) = 255;  // (4, 8) is 4 px from both: the upper one
  const EdgeMap e = edge_map(m);
  DistanceField d;
  make_backend("ref")->distance(e, {5}, d);
  EXPECT_EQ(d.squared(4, 4), 4);
  EXPECT_EQ(e.edges[d.nearest(4, 4)].x, 2);
  EXPECT_EQ(d.squared(4, 8), 4);  // (4, 6) is nearer still: 2 px to the left
  EXPECT_EQ(e.edges[d.nearest(4, 8)].x, 6);
  m(4, 6) = 0;
  const EdgeMap f = edge_map(m);
  make_backend("ref")->distance(f, {5}, d);
  EXPECT_EQ(d.squared(4, 8), 16);
  EXPECT_EQ(f.edges[d.nearest(4, 8)].y, 0);
}

TEST(RefDistance, EqualsBruteForceOnRandomMaps) {
  std::mt19937 rng(3);
  for (const cv::Size s : {cv::Size(7, 3), cv::Size(33, 17), cv::Size(64, 80)}) {
    for (const double density : {0.002, 0.05, 0.3}) {
      cv::Mat1b m(s, uchar(0));
      std::bernoulli_distribution on(density);
      for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) m(y, x) = on(rng) ? 255 : 0;
      m(s.height / 2, s.width / 3) = 255;
      const EdgeMap e = edge_map(m);
      for (const int radius : {2, 10, 200}) {  // 200: beyond the image, the exact transform everywhere
        DistanceField d;
        make_backend("ref")->distance(e, {radius}, d);
        for (int y = 0; y < s.height; ++y)
          for (int x = 0; x < s.width; ++x) {
            int best = INT_MAX;
            for (const auto& q : e.edges) best = std::min(best, (q.x - x) * (q.x - x) + (q.y - y) * (q.y - y));
            if (best > radius * radius) best = INT_MAX;
            ASSERT_EQ(d.squared(y, x), best) << s << " at " << x << "," << y << " radius " << radius;
            if (best == INT_MAX) {
              ASSERT_EQ(d.nearest(y, x), -1);
              continue;
            }
            const auto& n = e.edges.at(d.nearest(y, x));
            ASSERT_EQ((n.x - x) * (n.x - x) + (n.y - y) * (n.y - y), best) << "the nearest index is a nearest edge";
          }
      }
    }
  }
}
