// Stage "search" of the reference backend on constructed edge maps.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "host/pipeline/backends.hpp"
#include "ref/search.hpp"

using namespace thinobs;

namespace {

// Vertical edge lines at the given columns, gradient (gx, 0).
EdgeMap lines(int w, int h, const std::vector<std::pair<int, float>>& columns_gx) {
  EdgeMap e;
  e.mask = cv::Mat1b(h, w, uchar(0));
  e.index = cv::Mat1i(h, w, -1);
  for (int y = 0; y < h; ++y)
    for (const auto& [x, gx] : columns_gx) {
      e.mask(y, x) = 255;
      e.index(y, x) = static_cast<int>(e.edges.size());
      e.edges.push_back(edge_pixel(x, y, gx, 0));
    }
  return e;
}

SearchRequest along_row(float y, float x_from, float x_to, float gx) {
  SearchRequest r;
  r.origin_x = 0, r.origin_y = y;
  r.dir_x = 1, r.dir_y = 0;
  r.t_min = x_from, r.t_max = x_to;
  r.gx = gx, r.gy = 0;
  return r;
}

std::vector<SearchResult> run(const EdgeMap& e, const std::vector<SearchRequest>& rs, SearchParams p = {}) {
  std::vector<SearchResult> out;
  std::vector<float> listed;
  make_backend("ref")->search(e, rs, p, out, &listed);
  return out;
}

}  // namespace

TEST(RefSearch, OneCandidateGivesItsPositionAndNoSpread) {
  const auto r = run(lines(30, 5, {{10, 20.0f}}), {along_row(2, 0, 29, 20.0f)});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].count, 1);
  EXPECT_FLOAT_EQ(r[0].mean_t, 10);
  EXPECT_FLOAT_EQ(r[0].variance, 0);
}

TEST(RefSearch, TwoCandidatesGiveMeanAndVariance) {
  const auto r = run(lines(30, 5, {{10, 20.0f}, {14, 25.0f}}), {along_row(2, 0, 29, 20.0f)});
  EXPECT_EQ(r[0].count, 2);
  EXPECT_FLOAT_EQ(r[0].mean_t, 12);
  EXPECT_FLOAT_EQ(r[0].variance, 4);  // positions 10 and 14: (2^2 + 2^2) / 2
}

TEST(RefSearch, ACandidateSitsAtItsSubpixelCrossing) {
  EdgeMap e = lines(30, 5, {{10, 20.0f}});
  for (EdgePixel& p : e.edges) p.sx = 10.3f;
  EXPECT_FLOAT_EQ(run(e, {along_row(2, 0, 29, 20.0f)})[0].mean_t, 10.3f);
  // A slanted edge through (10.2, 2.3), normal (1, 1): it meets row 2 at x = 10.5.
  EdgeMap s = lines(30, 5, {});
  EdgePixel p = edge_pixel(10, 2, 14.0f, 14.0f);
  p.sx = 10.2f, p.sy = 2.3f;
  s.mask(2, 10) = 255, s.index(2, 10) = 0, s.edges.push_back(p);
  SearchRequest q = along_row(2, 0, 29, 14.0f);
  q.gy = 14.0f;
  const auto r = run(s, {q});
  ASSERT_EQ(r[0].count, 1);
  EXPECT_NEAR(r[0].mean_t, 10.5f, 1e-5);
}

TEST(RefSearch, AShallowEdgeGivesItsCrossingAParallelOneItsProjection) {
  // An edge through (10, 2.5) meets row 2 where (x - 10) nx + (2 - 2.5) ny = 0.
  const auto on_row_2 = [](float nx, float ny) {
    EdgeMap s = lines(30, 5, {});
    const float m = 14.0f / std::sqrt(nx * nx + ny * ny);
    EdgePixel p = edge_pixel(10, 2, nx * m, ny * m);
    p.sy = 2.5f;
    s.mask(2, 10) = 255, s.index(2, 10) = 0, s.edges.push_back(p);
    SearchRequest q = along_row(2, 0, 29, p.gx);
    q.gy = p.gy;
    return run(s, {q})[0];
  };
  // Normal (1, 4), 76 degrees from the row: the crossing, x = 12, two pixels from the edge pixel.
  const SearchResult shallow = on_row_2(1.0f, 4.0f);
  ASSERT_EQ(shallow.count, 1);
  EXPECT_NEAR(shallow.mean_t, 12.0f, 1e-4);
  // Normal (1, 20), 87 degrees: the crossing (x = 20) is lost in noise; the projection, x = 10.
  const SearchResult parallel = on_row_2(1.0f, 20.0f);
  ASSERT_EQ(parallel.count, 1);
  EXPECT_NEAR(parallel.mean_t, 10.0f, 1e-4);
}

TEST(RefSearch, ChecksRejectWrongDirectionAndMagnitude) {
  const EdgeMap e = lines(40, 5, {{5, -20.0f}, {10, 20.0f}, {15, 50.0f}, {20, 9.0f}, {25, 39.0f}});
  // Query gradient 20: 5 is reversed, 15 is 2.5x, 20 is under half, 25 is within 2x.
  const auto r = run(e, {along_row(1, 0, 39, 20.0f)});
  EXPECT_EQ(r[0].count, 2);
  EXPECT_FLOAT_EQ(r[0].mean_t, 17.5f);
  SearchParams loose;
  loose.max_magnitude_ratio = 3;
  EXPECT_EQ(run(e, {along_row(1, 0, 39, 20.0f)}, loose)[0].count, 4);
}

TEST(RefSearch, AngleCheckAt45Degrees) {
  EdgeMap e = lines(30, 5, {{10, 20.0f}});
  SearchRequest q = along_row(2, 0, 29, 10.0f);
  q.gy = 9.9f;  // just under 45 degrees off
  EXPECT_EQ(run(e, {q})[0].count, 1);
  q.gy = 10.5f;  // just over
  EXPECT_EQ(run(e, {q})[0].count, 0);
}

TEST(RefSearch, RangeAndImageBoundsLimitTheSegment) {
  const EdgeMap e = lines(30, 5, {{10, 20.0f}, {20, 20.0f}});
  EXPECT_EQ(run(e, {along_row(2, 12, 25, 20.0f)})[0].count, 1);
  EXPECT_EQ(run(e, {along_row(2, 12, 19.5f, 20.0f)})[0].count, 0) << "t = 12 .. 19 only";
  EXPECT_EQ(run(e, {along_row(7, 0, 29, 20.0f)})[0].count, 0) << "a row below the image";
  EXPECT_EQ(run(e, {along_row(2, 5, 4, 20.0f)})[0].count, 0) << "an empty range";
  // A diagonal segment visits each pixel once.
  SearchRequest d = along_row(0, 0, 6, 20.0f);
  d.dir_x = d.dir_y = static_cast<float>(M_SQRT1_2);
  const auto px = ref::segment_pixels(d, 30, 5);
  for (std::size_t i = 1; i < px.size(); ++i) EXPECT_FALSE(px[i].x == px[i - 1].x && px[i].y == px[i - 1].y);
  EXPECT_EQ(px.back().y, 4);
}

TEST(RefSearch, ClippingToTheImageKeepsEverySegmentPixel) {
  const int W = 64, H = 48;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> origin(-300.0f, 300.0f), angle(-3.1416f, 3.1416f), length(0.0f, 900.0f);
  const auto steps = [](const SearchRequest& r) { return r.t_max >= r.t_min ? std::floor(r.t_max - r.t_min) + 1 : 0; };
  double before = 0, after = 0;
  for (int i = 0; i < 20000; ++i) {
    SearchRequest r;
    r.origin_x = origin(rng), r.origin_y = origin(rng);
    const float a = i % 10 == 0 ? 0.0f : i % 10 == 1 ? 1e-6f : angle(rng);  // the axes and nearly them too
    r.dir_x = std::cos(a), r.dir_y = std::sin(a);
    r.t_min = static_cast<float>(static_cast<int>(length(rng)) - 450), r.t_max = r.t_min + length(rng);
    SearchRequest clipped = r;
    clip_to_image(clipped, W, H);
    const auto whole = ref::segment_pixels(r, W, H), kept = ref::segment_pixels(clipped, W, H);
    ASSERT_EQ(whole.size(), kept.size()) << "request " << i;
    for (std::size_t k = 0; k < whole.size(); ++k) {
      ASSERT_EQ(whole[k].x, kept[k].x) << "request " << i << " pixel " << k;
      ASSERT_EQ(whole[k].y, kept[k].y) << "request " << i << " pixel " << k;
      ASSERT_EQ(whole[k].t, kept[k].t) << "request " << i << " pixel " << k;
    }
    ASSERT_LE(steps(clipped), std::max<double>(steps(r), 0)) << "request " << i;
    before += steps(r), after += steps(clipped);
  }
  // Most of these segments lie off the image: clipping leaves a small part of their steps.
  EXPECT_LT(after, 0.2 * before);
}

TEST(RefSearch, ARowBandFindsTheEdgesOfTheRowsBesideAtTheirCrossingOfTheOwnRow) {
  // An edge along x + y = 14 (gradient along (1, 1)): on row y its crossing is at x = 10 + (4 - y).
  EdgeMap e;
  e.mask = cv::Mat1b(9, 30, uchar(0));
  e.index = cv::Mat1i(9, 30, -1);
  for (int y : {3, 5}) {  // only the rows beside the request's own row 4 have its pixels
    const int x = 10 + (4 - y);
    e.mask(y, x) = 255, e.index(y, x) = static_cast<int>(e.edges.size());
    e.edges.push_back(edge_pixel(x, y, 10.0f, 10.0f));
  }
  SearchRequest r = along_row(4, 0, 29, 10.0f);
  r.gy = 10.0f;
  SearchParams p;
  EXPECT_EQ(run(e, {r}, p)[0].count, 0) << "nothing on row 4 itself";
  p.row_band = 1, p.max_listed = 4;
  std::vector<SearchResult> out;
  std::vector<float> listed;
  make_backend("ref")->search(e, {r}, p, out, &listed);
  ASSERT_EQ(out[0].count, 2);
  // Both are the same edge line, which crosses row 4 at x = 10; row 3 (above) is listed first.
  EXPECT_FLOAT_EQ(listed[0], 10.0f);
  EXPECT_FLOAT_EQ(listed[1], 10.0f);
  EXPECT_NEAR(out[0].variance, 0.0f, 1e-9);
  // A request along another line ignores the band.
  SearchRequest slanted = r;
  slanted.dir_x = 0.6f, slanted.dir_y = 0.8f, slanted.origin_x = 5, slanted.origin_y = 0, slanted.t_min = 0, slanted.t_max = 8;
  EXPECT_EQ(run(e, {slanted}, p)[0].count, run(e, {slanted}, {})[0].count);
}
