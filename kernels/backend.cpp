// The OpenCL backend: the stages' host glue (kernels/edges.cpp, distance.cpp,
// search.cpp) on one in-order queue, with the edge maps they made kept on the
// device (DeviceMaps), so that the distance transform and the searches upload
// only their requests; a map from elsewhere is uploaded.
#include "kernels/backend.hpp"

#include <cstdlib>

#include "kernels/distance.hpp"
#include "kernels/edges.hpp"
#include "kernels/search.hpp"

namespace thinobs {

namespace {

class OpenClBackend final : public Backend {
 public:
  OpenClBackend(const opencl::Program& p, bool profile)
      : p_(p), queue_(p, profile), edges_(p), distance_(p), search_(p) {}

  const std::vector<DeviceTime>& device_times() const { return queue_.times(); }

  std::string name() const override { return "opencl"; }
  std::string device() const override { return p_.device.platform_name + " / " + p_.device.name; }
  bool runs_own_cpu_threads() const override { return p_.device.type == "CPU"; }
  bool keep_pixels_on_device(bool wanted) override { return pixels_on_device_ = wanted; }

  void edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out) override {
    start_edges(grey, plan, out);
    finish_edges(out);
  }
  void start_edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out) override {
    edges_.start(queue_, maps_, grey, plan, out);
  }
  void finish_edges(EdgeMap& out) override { edges_.finish(queue_, maps_, out, pixels_on_device_); }
  void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out) override {
    distance_.run(queue_, maps_, edges, params, out);
  }
  void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
              std::vector<SearchResult>& out, std::vector<float>* listed) override {
    search_.run(queue_, maps_, target, requests, params, out, listed);
  }

 private:
  const opencl::Program& p_;
  opencl::Queue queue_;
  opencl::DeviceMaps maps_;
  opencl::EdgeKernels edges_;
  opencl::DistanceKernels distance_;
  opencl::SearchKernels search_;
  bool pixels_on_device_ = false;  // the maps made leave their mask and index on the device
};

}  // namespace

std::unique_ptr<Backend> make_opencl_backend(const std::string& device_spec, opencl::KernelShape shape) {
  const char* profile = std::getenv(kProfileVariable);
  return std::make_unique<OpenClBackend>(opencl::program_for(opencl::choose_device(device_spec), shape),
                                         profile && std::string(profile) == "1");
}

std::vector<DeviceTime> opencl_device_times(const Backend& backend) {
  const auto* b = dynamic_cast<const OpenClBackend*>(&backend);
  return b ? b->device_times() : std::vector<DeviceTime>{};
}

}  // namespace thinobs
