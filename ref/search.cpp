#include "ref/search.hpp"

#include <cmath>

namespace thinobs::ref {

std::vector<SegmentPixel> segment_pixels(const SearchRequest& r, int width, int height) {
  std::vector<SegmentPixel> px;
  if (!(r.t_max >= r.t_min)) return px;
  const int steps = static_cast<int>(std::floor(r.t_max - r.t_min));
  for (int k = 0; k <= steps; ++k) {
    const float t = r.t_min + static_cast<float>(k);
    const int x = static_cast<int>(std::floor(r.origin_x + t * r.dir_x + 0.5f));
    const int y = static_cast<int>(std::floor(r.origin_y + t * r.dir_y + 0.5f));
    if (x < 0 || y < 0 || x >= width || y >= height) continue;
    if (!px.empty() && px.back().x == x && px.back().y == y) continue;
    px.push_back({x, y, t});
  }
  return px;
}

bool candidate_matches(const SearchRequest& r, const EdgePixel& c, const SearchParams& p) {
  const float q2 = r.gx * r.gx + r.gy * r.gy, c2 = c.gx * c.gx + c.gy * c.gy;
  if (!(q2 > 0.0f) || !(c2 > 0.0f)) return false;
  // Magnitudes within a factor of max_magnitude_ratio either way, compared squared.
  const float ratio2 = static_cast<float>(p.max_magnitude_ratio * p.max_magnitude_ratio);
  if (c2 > ratio2 * q2 || q2 > ratio2 * c2) return false;
  // Directions within max_angle: cos(angle) = dot / (|q| |c|), compared squared with the sign kept.
  const float dot = r.gx * c.gx + r.gy * c.gy;
  const float cos_max = static_cast<float>(std::cos(p.max_angle_deg * M_PI / 180.0));
  return dot > 0.0f && dot * dot >= cos_max * cos_max * q2 * c2;
}

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out) {
  out.assign(requests.size(), SearchResult{});
  for (std::size_t i = 0; i < requests.size(); ++i) {
    std::vector<float> ts;
    for (const SegmentPixel& p : segment_pixels(requests[i], target.mask.cols, target.mask.rows)) {
      const int e = target.index(p.y, p.x);
      if (e >= 0 && candidate_matches(requests[i], target.edges[e], params))
        ts.push_back(position_on_segment(requests[i], target.edges[e]));
    }
    SearchResult& r = out[i];
    r.count = static_cast<int>(ts.size());
    if (ts.empty()) continue;
    double mean = 0, var = 0;
    for (float t : ts) mean += t;
    mean /= ts.size();
    for (float t : ts) var += (t - mean) * (t - mean);
    r.mean_t = static_cast<float>(mean);
    r.variance = static_cast<float>(var / ts.size());
  }
}

}  // namespace thinobs::ref
