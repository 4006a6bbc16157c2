// Algorithm 1 and the labels' growth on constructed edge lists.
#include <gtest/gtest.h>

#include "fixtures.hpp"

#include "host/pipeline/labelling.hpp"

using namespace thinobs;

namespace {

RectifiedGeometry geometry() { return test::vga_geometry(); }
const Volume kVolume{-0.30, 0.30, -0.45, 0.27, 0.25, 1.5};

LabelEdge at(int x, int y, double depth_m, double sigma = 0.01, int frames = 5) { return {x, y, 1.0 / depth_m, sigma, frames}; }

// A wire 1 m ahead across the middle of the image: 60 edges.
std::vector<LabelEdge> wire() {
  std::vector<LabelEdge> e;
  for (int x = 250; x < 310; ++x) e.push_back(at(x, 240, 1.0));
  return e;
}

}  // namespace

TEST(Labelling, StableEdgesInsideTheVolumeAreObstacles) {
  auto e = wire();
  e.push_back(at(320, 240, 3.0));                // too far
  e.push_back(at(320, 400, 1.0));                // 0.32 m below the camera: under y_max? y = 0.32 > 0.27
  e.push_back(at(100, 240, 1.0));                // 0.44 m to the left: outside x
  e.push_back(at(300, 250, 1.0, 0.2));           // uncertain
  e.push_back(at(301, 250, 1.0, 0.01, 1));       // seen in only t_th frames
  LabelParams p;
  p.grow_sigma_factor = 0;  // Algorithm 1 alone
  const auto o = label_obstacles(e, geometry(), kVolume, p);
  for (int i = 0; i < 60; ++i) EXPECT_TRUE(o[i]) << i;
  for (std::size_t i = 60; i < e.size(); ++i) EXPECT_FALSE(o[i]) << i;
}

TEST(Labelling, CertaintyIsTheDepthsSigmaInMetres) {
  auto e = wire();  // joined to the wire's component, so that only certainty decides
  e.push_back(at(310, 240, 0.5, 0.3));   // sigma_z = 0.3 * 0.5^2 = 0.075 m: certain though sigma_rho is 6x the paper's 0.05
  e.push_back(at(311, 240, 1.4, 0.06));  // sigma_z = 0.06 * 1.4^2 = 0.118 m: not
  const auto o = label_obstacles(e, geometry(), kVolume, {});
  EXPECT_TRUE(o[60]);
  EXPECT_FALSE(o[61]);
}

TEST(Labelling, SmallComponentsAreDroppedOnlyBetweenTheCounts) {
  auto e = wire();
  // Three stray edges, far apart from each other and from the wire, all inside S.
  for (const int x : {200, 360, 420}) e.push_back(at(x, 200, 1.2));
  LabelParams p;
  auto o = label_obstacles(e, geometry(), kVolume, p);  // 63 in [20, 4000]: filtered
  EXPECT_TRUE(o[0]);
  for (std::size_t i = 60; i < e.size(); ++i) EXPECT_FALSE(o[i]) << "stray edge " << i;
  p.cnt_l = 100;  // 63 < cnt_l: likely no obstacle, no filtering
  o = label_obstacles(e, geometry(), kVolume, p);
  for (std::size_t i = 60; i < e.size(); ++i) EXPECT_TRUE(o[i]);
  p.cnt_l = 20;
  p.cnt_h = 50;  // 63 > cnt_h: surely an obstacle, no filtering
  o = label_obstacles(e, geometry(), kVolume, p);
  for (std::size_t i = 60; i < e.size(); ++i) EXPECT_TRUE(o[i]);
}

TEST(Labelling, NeighboursWithinNtJoinOneComponent) {
  // Edges 3 px apart (L1 < n_t = 4) chain into one component of 15; 6 px apart they stay single cells.
  std::vector<LabelEdge> chain, spread;
  for (int k = 0; k < 15; ++k) chain.push_back(at(200 + 3 * k, 240, 1.0));
  for (int k = 0; k < 15; ++k) spread.push_back(at(200 + 9 * k, 240, 1.0));
  std::vector<bool> oc(chain.size(), true), os(spread.size(), true);
  filter_small_components(chain, oc, 640, 480, {});
  filter_small_components(spread, os, 640, 480, {});
  for (bool b : oc) EXPECT_TRUE(b);
  for (bool b : os) EXPECT_FALSE(b);
}

TEST(Labelling, LabelsGrowIntoEdgesNextToThemAtTheirDepth) {
  // The wire's confirmed edges, then its continuation to the right seen in
  // one frame only (t_th) with a vaguer depth: a chain 4 px (a cell) a step.
  auto e = wire();
  for (int x = 312; x < 360; x += 4) e.push_back(at(x, 240, 1.0, 0.2, 1));  // sigma_z 0.2 m, under 3 x 0.11
  const std::size_t chain_end = e.size();
  e.push_back(at(280, 246, 1.3, 0.05, 1));    // next to the wire but 0.3 m behind it: 3.5 of its sigmas (0.085 m)
  e.push_back(at(281, 246, 1.0, 0.4, 1));     // at its depth but too vague (0.4 m)
  e.push_back(at(282, 246, 1.0, 0.01, 0));    // never matched
  e.push_back(at(250, 260, 1.0, 0.01, 1));    // 20 px (5 cells) below the wire: beyond grow_cells
  e.push_back(at(282, 248, 2.0, 0.01, 1));    // outside S (too far), whatever its neighbours
  LabelWorkspace ws;
  std::vector<bool> o;
  EXPECT_EQ(label_obstacles(e, geometry(), kVolume, {}, o, ws), 60) << "the alarm's count: the labels before growth";
  for (std::size_t i = 0; i < chain_end; ++i) {
    EXPECT_TRUE(o[i]) << "edge " << i << " at x " << e[i].x;
    EXPECT_EQ(ws.grown[i], i >= 60) << "edge " << i << ": grown, or Algorithm 1's";
  }
  for (std::size_t i = chain_end; i < e.size(); ++i) EXPECT_FALSE(o[i]) << "edge " << i;
  // No confirmed label, no growth: the chain alone stays unlabelled.
  const std::vector<LabelEdge> alone(e.begin() + 60, e.begin() + static_cast<std::ptrdiff_t>(chain_end));
  EXPECT_EQ(label_obstacles(alone, geometry(), kVolume, {}, o, ws), 0);
  for (bool b : o) EXPECT_FALSE(b);
  // Off, the chain is not labelled either.
  LabelParams off;
  off.grow_sigma_factor = 0;
  label_obstacles(e, geometry(), kVolume, off, o, ws);
  for (std::size_t i = 60; i < e.size(); ++i) EXPECT_FALSE(o[i]) << "edge " << i;
}

TEST(Labelling, AFloorEdgeLiftedIntoTheVolumeByItsDepthErrorIsNotAnObstacle) {
  // vga: the camera 0.30 m above the floor, S's bottom 3 cm above it (y_max
  // 0.27). A floor edge 1 m ahead seen 12 % too near, with a depth sigma of
  // 5 cm: its point lies 6 mm inside S, but one sigma farther along its ray
  // it lies below S's bottom. A wire at the same place and sigma, 10 cm up, stays.
  const RectifiedGeometry g = geometry();
  const auto row_of = [&](double height_below_camera, double z) { return static_cast<int>(std::lround(g.cy + g.fy * height_below_camera / z)); };
  std::vector<LabelEdge> e;
  for (int x = 250; x < 310; ++x) {
    const double z_true = 1.0, z_seen = 0.88;  // the floor's row at 1 m, its depth 12 % short
    e.push_back({x, row_of(0.30, z_true), 1.0 / z_seen, 0.05 / (z_seen * z_seen), 5});
  }
  for (int x = 250; x < 310; ++x) e.push_back({x, row_of(0.20, 1.0), 1.0, 0.05, 5});
  LabelParams p;
  p.grow_sigma_factor = 0;
  p.ray_margin_sigmas = 0;
  auto o = label_obstacles(e, g, kVolume, p);
  ASSERT_TRUE(o[0]) << "on its point alone the lifted floor edge is inside S";
  p.ray_margin_sigmas = LabelParams{}.ray_margin_sigmas;
  o = label_obstacles(e, g, kVolume, p);
  for (int i = 0; i < 60; ++i) EXPECT_FALSE(o[i]) << "floor edge " << i;
  for (int i = 60; i < 120; ++i) EXPECT_TRUE(o[i]) << "wire edge " << i;
}
