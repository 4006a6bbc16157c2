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

void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
            std::vector<SearchResult>& out) {
  const CandidateCheck matches(params);
  out.assign(requests.size(), SearchResult{});
  for (std::size_t i = 0; i < requests.size(); ++i) {
    CandidateSummary summary;
    for (const SegmentPixel& p : segment_pixels(requests[i], target.mask.cols, target.mask.rows)) {
      const int e = target.index(p.y, p.x);
      if (e >= 0 && matches(requests[i], target.edges[e])) summary.add(position_on_segment(requests[i], target.edges[e]));
    }
    out[i] = summary.result();
  }
}

}  // namespace thinobs::ref
