#include "kernels/search.hpp"

#include <algorithm>

#include "stages/candidates.hpp"

namespace thinobs::opencl {

SearchKernels::SearchKernels(const Program& p) : search_(p.program, "search_segments") {}

void SearchKernels::run(Queue& queue, DeviceMaps& maps, const EdgeMap& target,
                        const std::vector<SearchRequest>& requests, const SearchParams& params,
                        std::vector<SearchResult>& out, std::vector<float>* listed) {
  out.resize(requests.size());
  const std::size_t K = static_cast<std::size_t>(std::max(0, params.max_listed));
  if (K) listed->resize(requests.size() * K);
  if (requests.empty()) return;
  const int W = target.index.cols, H = target.index.rows;
  const std::size_t n = requests.size();
  const cl::Context& c = queue.context();
  const CandidateCheck check(params);
  DeviceMap& map = maps.on_device(target, queue);
  queue.write("write requests", requests_.at_least(c, n * sizeof(SearchRequest)), n * sizeof(SearchRequest),
              requests.data());
  // The listed positions' buffer is there (a float at least) even when none are listed.
  cl::Buffer& listed_buffer = listed_.at_least(c, std::max<std::size_t>(1, n * K) * sizeof(float));
  queue.run_walks(search_, static_cast<int>(n), map.index(), map.bits(), map.before(), map.edges(),
                  map.raster_order ? 1 : 0, W, H, requests_(), static_cast<int>(n), check.ratio2(), check.cos_max2(),
                  std::max(0, params.row_band), static_cast<int>(K), listed_buffer,
                  results_.at_least(c, n * sizeof(SearchResult)));
  if (K) queue.read("read listed positions", listed_(), n * K * sizeof(float), listed->data());
  queue.read("read results", results_(), n * sizeof(SearchResult), out.data(), CL_TRUE);
  queue.settle();
}

}  // namespace thinobs::opencl
