#pragma once
// The host glue of kernels/search.cl: the requests uploaded, a work-item a
// segment over a map on the device, the results (and listed positions) read back.
#include <vector>

#include "kernels/buffers.hpp"

namespace thinobs::opencl {

class SearchKernels {
 public:
  explicit SearchKernels(const Program& p);
  void run(Queue& queue, DeviceMaps& maps, const EdgeMap& target, const std::vector<SearchRequest>& requests,
           const SearchParams& params, std::vector<SearchResult>& out, std::vector<float>* listed);

 private:
  Kernel search_;
  Buffer requests_, results_, listed_;
};

}  // namespace thinobs::opencl
