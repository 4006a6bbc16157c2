#pragma once
// The one interface of the data-parallel stages. Three implementations:
// ref/ (scalar C++, the meaning of each stage), simd/ (xsimd) and kernels/
// (OpenCL C), each with its factory in its own backend.hpp; make_backend
// (host/pipeline/backends.hpp) chooses among them by name. Outputs are
// filled in place so that a backend can reuse its buffers from frame to frame.
#include <memory>
#include <string>

#include "stages/stages.hpp"

namespace thinobs {

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  virtual std::string device() const { return "cpu"; }  // where it runs (an OpenCL device's name)
  // Does it run threads of its own on the host's cores (OpenCL on a CPU device)?
  virtual bool runs_own_cpu_threads() const { return false; }

  virtual void edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out) = 0;
  // The same in two halves, so that a device can extract a view's edges
  // while the host does other work: start_edges, then anything but another
  // edges call, then finish_edges with the same `out` (not to be read
  // before; a second start drops an unfinished one). By default the first
  // half does it all.
  virtual void start_edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out) { edges(grey, plan, out); }
  virtual void finish_edges(EdgeMap& /*out*/) {}
  // Maps from now on with their mask and index on the device only
  // (EdgeMap::host_pixels false), when wanted and the backend keeps maps on
  // a device: two reads fewer a view for a caller that needs only the list.
  // Returns whether it will; by default not. Every backend takes such maps.
  virtual bool keep_pixels_on_device(bool /*wanted*/) { return false; }
  virtual void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out) = 0;
  // With params.max_listed > 0, `listed` gets the candidates' positions (SearchParams).
  virtual void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
                      std::vector<SearchResult>& out, std::vector<float>* listed = nullptr) = 0;
};

}  // namespace thinobs
