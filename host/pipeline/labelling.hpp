#pragma once
// Obstacle labelling (paper Algorithm 1) and the vision alarm: an edge is an
// obstacle when its depth is certain, it was matched in more than t_th frames
// and its 3-D point lies in S; when the count is between cnt_l and cnt_h,
// small connected groups of obstacle edges are dropped.
//
// Then the labels grow: an edge in S one frame short of t_th or up to
// grow_sigma_factor times less certain joins them when labels within
// grow_cells cells lie at its depth (their mean depth within
// grow_agree_sigmas of its depth sigmas), repeated while edges join. A thin
// obstacle's outline comes into view piece by piece and its far-off depths
// are vaguer (a horizontal cable's most of all): growth marks those pieces
// once the rest of it is confirmed. The alarm and the nearest obstacle come
// from Algorithm 1's labels only, so they stay on their evidence.
//
// "Certain" is a bound on the depth's sigma in metres (sigma_rho / rho^2),
// where the paper bounds the inverse depth's (sigma_th): whether an edge lies
// in S is a question in metres, and a fixed sigma_rho asks 4.5 times more of
// an edge at 0.7 m than of one at 1.5 m. The default, 0.11 m, is the paper's
// sigma_th of 0.05 1/m at S's far end (1.5 m); nearer edges may be less
// certain in inverse depth (docs/DETECTOR.md step 7).
#include <opencv2/core.hpp>
#include <vector>

#include "host/types.hpp"

namespace thinobs {

struct LabelParams {
  double depth_sigma_th = 0.11;  // [m]: standard deviation of the depth (sigma_rho / rho^2)
  // Frames an edge must have been matched in (more than this). Stereo: 1, a
  // label the frame after an edge's first match; each frame's stereo match
  // measures its depth on its own (mono: MonoParams::t_th).
  int t_th = 1;
  int cnt_l = 20, cnt_h = 4000;  // filter small components only between these counts
  int n_t = 4;             // neighbourhood: L1 distance under n_t, on an image shrunk by n_t
  int min_component = 12;  // obstacle pixels a component needs to stay
  // Vision alarm at this many obstacle edges at 640x480, scaled with the
  // image's linear size (an obstacle's outline, and its edges, grow with it;
  // the detector scales it): a wrongly placed patch of floor or wall texture
  // has up to about 20 per 12,000 edges of the budget (threshold.target_edges
  // 24,000: 60), while a thin obstacle inside S spans 100 px and more, two
  // flanks of edges.
  int alarm_edges = 60;
  double grow_sigma_factor = 3;  // growth: a joining edge's depth sigma under this times depth_sigma_th (0: no growth)
  int grow_cells = 2;            // ... with labels within this many cells (of n_t px) either way
  double grow_agree_sigmas = 2;  // ... whose mean depth is within this many of its depth sigmas
  // An edge is inside S only when its ray is inside S's sides (not its near
  // and far ends) from this many depth sigmas nearer to as many farther: a
  // depth error moves a point along its ray, and the floor's edges lie just
  // below S's lower side, where a small error lifts them in (0: the point
  // alone). Two sigmas: a floor edge's stereo match, repeated frame after
  // frame, errs the same way each time, so one sigma is passed too often.
  double ray_margin_sigmas = 2;
};

struct LabelEdge {
  int x = 0, y = 0;     // pixel
  double rho = 0;       // inverse depth [1/m]
  double sigma = 0;     // its standard deviation
  int frames = 0;       // t: frames the edge was matched in
};

// Buffers reused from call to call, and which labels came from growth.
struct LabelWorkspace {
  std::vector<bool> grown;  // per edge: labelled by growth, not by Algorithm 1
  cv::Mat1d depth_sum;      // per cell of n_t px: the labelled edges' depths summed
  cv::Mat1i count;          // ... and counted (both zero between calls)
  std::vector<cv::Point> touched;
  std::vector<std::size_t> labels, candidates, joining;
};

// One flag per edge, into `obstacle` (its buffer reused), ws.grown telling
// the grown ones; returns how many are Algorithm 1's labels (what the vision
// alarm counts).
int label_obstacles(const std::vector<LabelEdge>& edges, const RectifiedGeometry& g, const Volume& volume,
                    const LabelParams& p, std::vector<bool>& obstacle, LabelWorkspace& ws);
inline std::vector<bool> label_obstacles(const std::vector<LabelEdge>& edges, const RectifiedGeometry& g,
                                         const Volume& volume, const LabelParams& p) {
  std::vector<bool> obstacle;
  LabelWorkspace ws;
  label_obstacles(edges, g, volume, p, obstacle, ws);
  return obstacle;
}

// FILTERSMALLCONNECTEDCOMPONENTS: clears the flags of components (cells of
// n_t x n_t pixels, 8-connected) holding fewer than min_component obstacle edges.
void filter_small_components(const std::vector<LabelEdge>& edges, std::vector<bool>& obstacle, int width, int height,
                             const LabelParams& p);

}  // namespace thinobs
