// Stage "edges" of the reference backend on hand-made images with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "host/pipeline/backends.hpp"
#include "ref/edges.hpp"

using namespace thinobs;

namespace {

cv::Mat1b step_image(int w, int h, int step_x, uchar left, uchar right) {
  cv::Mat1b m(h, w, left);
  m.colRange(step_x, w).setTo(right);
  return m;
}

EdgeMap run_edges(const cv::Mat1b& img, EdgeParams p = {}) {
  EdgeMap out;
  make_backend("ref")->edges(img, edge_plan(p), out);
  return out;
}

}  // namespace

TEST(RefEdges, PlanQuantisesTheGaussiansExactly) {
  EdgeParams p;
  p.sigma0 = 1.7818;
  const EdgePlan plan = edge_plan(p);
  int s0 = 0, s1 = 0;
  for (int t : plan.taps0) s0 += t;
  for (int t : plan.taps1) s1 += t;
  EXPECT_EQ(s0, 256);
  EXPECT_EQ(s1, 256);
  EXPECT_EQ(plan.taps0.size(), 2 * 6 + 1u) << "3 sigma of 1.78 px";
  EXPECT_GT(plan.taps1.size(), plan.taps0.size());
  EXPECT_EQ(plan.high_sq, 8 * 32 * 8 * 32);
  for (std::size_t i = 0; i < plan.taps0.size() / 2; ++i) EXPECT_EQ(plan.taps0[i], plan.taps0[plan.taps0.size() - 1 - i]);
}

TEST(RefEdges, BlurKeepsAConstantImageAndIsInSixteenths) {
  const cv::Mat1w b = ref::blur(cv::Mat1b(9, 7, uchar(100)), edge_plan({}).taps0);
  for (int y = 0; y < b.rows; ++y)
    for (int x = 0; x < b.cols; ++x) ASSERT_EQ(b(y, x), 1600);
}

TEST(RefEdges, ConstantAndTinyImagesHaveNoEdges) {
  for (const cv::Size s : {cv::Size(1, 1), cv::Size(7, 3), cv::Size(64, 48)}) {
    const EdgeMap e = run_edges(cv::Mat1b(s, uchar(77)));
    EXPECT_TRUE(e.edges.empty()) << s;
    EXPECT_EQ(cv::countNonZero(e.mask), 0);
  }
}

TEST(RefEdges, AStepGivesOneVerticalLineWithTheRightGradient) {
  const EdgeMap e = run_edges(step_image(40, 30, 20, 50, 200));
  ASSERT_FALSE(e.edges.empty());
  int on_line = 0;
  for (const auto& p : e.edges) {
    EXPECT_TRUE(p.x == 19 || p.x == 20) << "at x " << p.x;  // the step lies between columns 19 and 20
    EXPECT_GT(p.gx, 0.0f);
    EXPECT_NEAR(p.gy, 0.0f, 1e-6);
    on_line += 1;
  }
  EXPECT_EQ(on_line, 30) << "one pixel per row";
  // The central difference across a blurred 150-level step: a good fraction of 150 / 2 per px.
  EXPECT_GT(e.edges[0].magnitude, 20.0f);
  EXPECT_LT(e.edges[0].magnitude, 75.0f);
  // The list is in raster order and the index map points into it.
  for (std::size_t i = 0; i < e.edges.size(); ++i) {
    EXPECT_EQ(e.index(e.edges[i].y, e.edges[i].x), static_cast<int>(i));
    if (i > 0) {
      EXPECT_LT(e.edges[i - 1].y, e.edges[i].y);
    }
  }
  EXPECT_EQ(e.strong, 30);
}

TEST(RefEdges, SubpixelCrossingFollowsAStepBetweenPixels) {
  // Straight steps at five angles and four offsets, area-sampled (16 x 16
  // samples a pixel): every crossing lies within 0.06 px of the true line
  // (0.049 at worst, 0.019 on average as measured), with no bias.
  double sum = 0;
  int n = 0;
  for (const double angle : {0.0, 0.2, 0.5, 0.785, 1.1})
    for (const double offset : {0.0, 0.25, 0.5, 0.75}) {
      const double c = std::cos(angle), s = std::sin(angle), cx = 24 + offset, cy = 24;
      cv::Mat1b m(48, 48);
      for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x) {
          int bright = 0;
          for (int a = 0; a < 16; ++a)
            for (int b = 0; b < 16; ++b)
              bright += c * (x - 0.5 + (a + 0.5) / 16 - cx) + s * (y - 0.5 + (b + 0.5) / 16 - cy) > 0;
          m(y, x) = cv::saturate_cast<uchar>(60 + 120 * bright / 256.0);
        }
      for (const auto& p : run_edges(m).edges) {
        if (std::abs(p.x - 24) > 10 || std::abs(p.y - 24) > 10) continue;  // away from the image border
        const double d = c * (p.sx - cx) + s * (p.sy - cy);
        EXPECT_LT(std::abs(d), 0.06) << "angle " << angle << " offset " << offset << " at " << p.x << "," << p.y;
        sum += d;
        ++n;
      }
    }
  ASSERT_GT(n, 300);
  EXPECT_LT(std::abs(sum / n), 0.005);
}

TEST(RefEdges, HysteresisKeepsWeakEdgesLinkedToStrongOnesOnly) {
  // A step at x = 20 whose contrast fades from 80 levels at the top to 8 at the
  // bottom (strong above, weak below, one line), and at x = 60 a weak step of
  // 20 levels on its own.
  cv::Mat1b img(60, 80, uchar(100));
  for (int y = 0; y < 60; ++y) img(cv::Rect(20, y, 25, 1)).setTo(100 + 80 - (72 * y) / 59);
  img(cv::Rect(60, 0, 20, 60)).setTo(120);
  EdgeParams p;
  p.high_threshold = 10;
  p.low_threshold = 1.5;
  const EdgeMap e = run_edges(img, p);
  int weak_linked = 0, weak_alone = 0;
  for (const auto& q : e.edges) {
    if (q.x >= 18 && q.x <= 21 && q.y >= 45) ++weak_linked;
    if (q.x >= 58) ++weak_alone;
  }
  EXPECT_EQ(weak_linked, 15) << "the faded part of the line is kept through its strong part";
  EXPECT_EQ(weak_alone, 0) << "a weak edge with no strong neighbour is dropped";
  EXPECT_LT(e.strong, static_cast<int>(e.edges.size()));
  // Without linking (low = high) the faded part goes too.
  p.low_threshold = 10;
  for (const auto& q : run_edges(img, p).edges) EXPECT_LT(q.y, 45);
}

TEST(RefEdges, ThinDarkLineGivesEdgesOnBothSides) {
  cv::Mat1b img(40, 60, uchar(180));
  img.col(30).setTo(60);  // a one-pixel wire
  const EdgeMap e = run_edges(img);
  bool left = false, right = false;
  for (const auto& q : e.edges) {
    if (q.x < 30 && q.gx < 0) left = true;
    if (q.x > 30 && q.gx > 0) right = true;
  }
  EXPECT_TRUE(left && right) << "both flanks of the wire are edges, gradients pointing away from it";
}

TEST(RefEdges, AWireFainterThanTheThresholdIsKeptByItsTwoFlanks) {
  // A one-pixel wire 30 grey levels darker, and a step of about the same
  // gradient (12 levels: the wire's flanks' gradient is about a third of a
  // step's of its contrast).
  cv::Mat1b img(40, 80, uchar(150));
  img.col(20).setTo(120);
  img.colRange(60, 80).setTo(162);
  const auto columns = [](const EdgeMap& e) {
    int wire = 0, step = 0;
    for (const auto& q : e.edges) (q.x < 40 ? wire : step)++;
    return std::pair<int, int>(wire, step);
  };
  EdgeParams p;
  p.high_threshold = 4.5, p.low_threshold = 2.25;
  EdgeMap on, off;
  ref::edges(img, edge_plan(p), on);
  const double wire_gradient = [&] {
    double m = 0;
    for (const auto& q : on.edges)
      if (q.x < 40) m = std::max(m, double(q.magnitude));
    return m;
  }();
  EXPECT_LT(wire_gradient, p.high_threshold) << "the wire's flanks are below the strong threshold";
  EXPECT_GT(columns(on).first, 60) << "both flanks of the wire, all down it";
  EXPECT_EQ(columns(on).second, 0) << "a step of about the same gradient is not boosted";
  EdgeParams lower = p;
  lower.high_threshold = 3.0, lower.low_threshold = 1.5;
  EXPECT_GT(columns(run_edges(img, lower)).second, 30) << "the step is there at a lower threshold";
  p.line_boost = 0;
  ref::edges(img, edge_plan(p), off);
  EXPECT_EQ(columns(off).first, 0) << "without the boost the wire is lost";
}
