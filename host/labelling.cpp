#include "host/labelling.hpp"

#include <opencv2/imgproc.hpp>

namespace thinobs {

void label_obstacles(const std::vector<LabelEdge>& edges, const RectifiedGeometry& g, const Volume& volume,
                     const LabelParams& p, std::vector<bool>& obstacle) {
  obstacle.assign(edges.size(), false);
  int count = 0;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const LabelEdge& e = edges[i];
    if (!(e.rho > 0) || !(e.sigma < p.depth_sigma_th * e.rho * e.rho) || !(e.frames > p.t_th)) continue;
    if (!volume.contains(g.back_project(e.x, e.y, 1.0 / e.rho))) continue;
    obstacle[i] = true;
    ++count;
  }
  // Few: probably no obstacle; many: surely one. Only in between is filtering worth its time.
  if (count >= p.cnt_l && count <= p.cnt_h) filter_small_components(edges, obstacle, g.width, g.height, p);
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
