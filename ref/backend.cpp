// The reference backend: the stages of ref/ behind the Backend interface.
#include "stages/backend.hpp"
#include "ref/distance.hpp"
#include "ref/edges.hpp"
#include "ref/search.hpp"

namespace thinobs {

namespace {

class RefBackend final : public Backend {
 public:
  std::string name() const override { return "ref"; }
  void edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out) override {
    ref::edges(grey, plan, out);
    out.host_pixels = true;
  }
  void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out) override {
    ref::distance(with_host_pixels(edges, pixels_), params, out);
  }
  void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
              std::vector<SearchResult>& out, std::vector<float>* listed) override {
    ref::search(with_host_pixels(target, pixels_), requests, params, out, listed);
  }

 private:
  EdgeMap pixels_;  // a map's pixels made on the host, for one whose pixels stayed on a device
};

}  // namespace

std::unique_ptr<Backend> make_ref_backend() { return std::make_unique<RefBackend>(); }

}  // namespace thinobs
