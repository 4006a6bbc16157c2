#include "host/pipeline/labelling.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace thinobs {

namespace {

constexpr int kGrowPasses = 16;  // a chain of joining edges grows by up to grow_cells cells a pass

// An edge with its depth under a bound on its sigma (in metres), in S, and
// its ray inside S's sides over margin_sigmas of its depth's sigma either way.
bool in_volume(const LabelEdge& e, double depth_sigma_th, double margin_sigmas, const RectifiedGeometry& g,
               const Volume& volume) {
  if (!(e.rho > 0 && e.sigma < depth_sigma_th * e.rho * e.rho)) return false;
  const double z = 1.0 / e.rho;
  if (!volume.contains(g.back_project(e.x, e.y, z))) return false;
  if (margin_sigmas <= 0) return true;
  const double dz = margin_sigmas * e.sigma * z * z;
  Volume sides = volume;
  sides.z_min = -1e30, sides.z_max = 1e30;
  return sides.contains(g.back_project(e.x, e.y, z + dz)) && sides.contains(g.back_project(e.x, e.y, std::max(1e-3, z - dz)));
}

// Does a candidate lie at the depth of the labels within grow_cells cells?
bool agrees(const LabelEdge& e, const LabelParams& p, const LabelWorkspace& ws) {
  const double depth = 1.0 / e.rho, tolerance = p.grow_agree_sigmas * e.sigma * depth * depth;
  const int cx = e.x / p.n_t, cy = e.y / p.n_t, r = p.grow_cells;
  for (int y = std::max(0, cy - r); y <= std::min(ws.count.rows - 1, cy + r); ++y)
    for (int x = std::max(0, cx - r); x <= std::min(ws.count.cols - 1, cx + r); ++x)
      if (ws.count(y, x) > 0 && std::abs(ws.depth_sum(y, x) / ws.count(y, x) - depth) < tolerance) return true;
  return false;
}

}  // namespace

int label_obstacles(const std::vector<LabelEdge>& edges, const RectifiedGeometry& g, const Volume& volume,
                    const LabelParams& p, std::vector<bool>& obstacle, LabelWorkspace& ws) {
  obstacle.assign(edges.size(), false);
  ws.grown.assign(edges.size(), false);
  ws.candidates.clear();
  // One test of S an edge, under the wider of the two sigma bounds: the
  // edges that may be labels or may grow into them.
  const double growth_th = std::max(1.0, p.grow_sigma_factor) * p.depth_sigma_th;
  ws.labels.clear();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const LabelEdge& e = edges[i];
    if (e.frames < p.t_th || !in_volume(e, growth_th, p.ray_margin_sigmas, g, volume)) continue;
    const double bound = e.rho * e.rho * p.depth_sigma_th;
    if (e.frames > p.t_th && e.sigma < bound)
      obstacle[i] = true, ws.labels.push_back(i);
    else if (e.sigma < p.grow_sigma_factor * bound)
      ws.candidates.push_back(i);
  }
  int count = static_cast<int>(ws.labels.size());
  // Few: probably no obstacle; many: surely one. Only in between is filtering worth its time.
  if (count >= p.cnt_l && count <= p.cnt_h) {
    filter_small_components(edges, obstacle, g.width, g.height, p);
    count = static_cast<int>(std::count(obstacle.begin(), obstacle.end(), true));
  }
  if (count == 0 || p.grow_sigma_factor <= 0) return count;
  // Growth. The labels the filter dropped may grow back, as candidates (in edge order).
  if (count < static_cast<int>(ws.labels.size())) {
    for (std::size_t i : ws.labels)
      if (!obstacle[i]) ws.candidates.push_back(i);
    std::sort(ws.candidates.begin(), ws.candidates.end());
  }
  // The cells' sums of labelled depths, zero between calls: the touched
  // cells are cleared at the end.
  const cv::Size cells((g.width + p.n_t - 1) / p.n_t, (g.height + p.n_t - 1) / p.n_t);
  if (ws.count.size() != cells) ws.count = cv::Mat1i::zeros(cells), ws.depth_sum = cv::Mat1d::zeros(cells);
  ws.touched.clear();
  const auto add = [&](const LabelEdge& e) {
    const int cx = e.x / p.n_t, cy = e.y / p.n_t;
    if (ws.count(cy, cx)++ == 0) ws.touched.push_back({cx, cy});
    ws.depth_sum(cy, cx) += 1.0 / e.rho;
  };
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (obstacle[i]) add(edges[i]);
  // Each pass joins the candidates next to the labels so far (decided on
  // the sums before the pass); a bound on passes bounds the time.
  for (int pass = 0; pass < kGrowPasses && !ws.candidates.empty(); ++pass) {
    ws.joining.clear();
    std::size_t waiting = 0;  // the candidates that stay, moved to the front
    for (std::size_t k = 0; k < ws.candidates.size(); ++k) {
      const std::size_t i = ws.candidates[k];
      if (agrees(edges[i], p, ws))
        ws.joining.push_back(i);
      else
        ws.candidates[waiting++] = i;
    }
    if (ws.joining.empty()) break;
    ws.candidates.resize(waiting);
    for (std::size_t i : ws.joining) obstacle[i] = true, ws.grown[i] = true, add(edges[i]);
  }
  for (const cv::Point& c : ws.touched) ws.count(c.y, c.x) = 0, ws.depth_sum(c.y, c.x) = 0.0;
  return count;
}

void filter_small_components(const std::vector<LabelEdge>& edges, std::vector<bool>& obstacle, int width, int height,
                             const LabelParams& p) {
  const int cw = (width + p.n_t - 1) / p.n_t, ch = (height + p.n_t - 1) / p.n_t;
  cv::Mat1i cells(ch, cw, 0);  // obstacle edges per cell of the shrunk image
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (obstacle[i]) ++cells(edges[i].y / p.n_t, edges[i].x / p.n_t);
  cv::Mat1i labels;
  const int n = cv::connectedComponents(cells > 0, labels, 8, CV_32S);
  std::vector<int> size(n, 0);
  for (int y = 0; y < ch; ++y)
    for (int x = 0; x < cw; ++x) size[labels(y, x)] += cells(y, x);
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (obstacle[i] && size[labels(edges[i].y / p.n_t, edges[i].x / p.n_t)] < p.min_component) obstacle[i] = false;
}

}  // namespace thinobs
