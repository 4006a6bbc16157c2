// The SIMD backend of one instruction set (simd/isa.hpp): the stages of
// simd/ behind the Backend interface, with the buffers they keep from frame
// to frame.
#include "simd/distance.hpp"
#include "simd/edges.hpp"
#include "simd/lanes.hpp"
#include "simd/search.hpp"
#include "stages/backend.hpp"

namespace thinobs::simd {
inline namespace THINOBS_SIMD_ISA {

namespace {

class SimdBackend final : public Backend {
 public:
  std::string name() const override { return "simd"; }
  std::string device() const override { return std::string("cpu (") + instruction_set() + ")"; }
  void edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out) override {
    simd::edges(grey, plan, out, edges_);
    out.host_pixels = true;
  }
  void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out) override {
    simd::distance(with_host_pixels(edges, pixels_), params, out, distance_);
  }
  void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
              std::vector<SearchResult>& out, std::vector<float>* listed) override {
    simd::search(with_host_pixels(target, pixels_), requests, params, out, search_, listed);
  }

 private:
  simd::EdgeWorkspace edges_;
  simd::DistanceWorkspace distance_;
  simd::SearchWorkspace search_;
  EdgeMap pixels_;  // a map's pixels made on the host, for one whose pixels stayed on a device
};

}  // namespace

std::unique_ptr<Backend> make_backend() { return std::make_unique<SimdBackend>(); }

}  // namespace THINOBS_SIMD_ISA
}  // namespace thinobs::simd
