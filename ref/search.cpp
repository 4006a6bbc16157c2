#include "ref/search.hpp"

#include <algorithm>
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
            std::vector<SearchResult>& out, std::vector<float>* listed) {
  const CandidateCheck matches(params);
  const std::size_t K = static_cast<std::size_t>(std::max(0, params.max_listed));
  out.assign(requests.size(), SearchResult{});
  if (K) listed->resize(requests.size() * K);
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const SearchRequest& r = requests[i];
    CandidateSummary summary;
    const int rows = along_a_row(r) ? 1 + 2 * std::max(0, params.row_band) : 1;
    for (int j = 0; j < rows; ++j) {
      SearchRequest walked = r;  // the band's row j; positions stay on the request's own line
      walked.origin_y += static_cast<float>(band_row_offset(j));
      for (const SegmentPixel& p : segment_pixels(walked, target.mask.cols, target.mask.rows)) {
        const int e = target.index(p.y, p.x);
        if (e < 0 || !matches(r, target.edges[e])) continue;
        const float t = position_on_segment(r, target.edges[e]);
        const std::size_t k = static_cast<std::size_t>(summary.result().count);
        if (k < K) (*listed)[i * K + k] = t;
        summary.add(t);
      }
    }
    out[i] = summary.result();
  }
}

}  // namespace thinobs::ref
