// Speed of each data-parallel stage on each backend: the reference, every simd
// copy this CPU runs and OpenCL, on the left view of a rendered frame at
// 640x480 and 1280x720 with the detector's default parameters. The search is
// stereo's: every left edge's row into the right view's edges, 64 px long.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/frames.hpp"
#include "host/pipeline/backends.hpp"
#include "host/pipeline/detector.hpp"

using namespace thinobs;

namespace {

struct StageInput {
  cv::Mat1b left, right;
  EdgePlan plan;
  EdgeMap left_edges, right_edges;
  std::vector<SearchRequest> requests;
};

const StageInput& stage_input(int w, int h) {
  static std::map<std::pair<int, int>, StageInput> cache;
  StageInput& in = cache[{w, h}];
  if (in.left.empty()) {
    const bench::Frame f = bench::render_pair(w, h);
    in.left = f.left, in.right = f.right;
    in.plan = edge_plan(DetectorConfig{}.edges);
    const auto ref = make_backend("ref");
    ref->edges(in.left, in.plan, in.left_edges);
    ref->edges(in.right, in.plan, in.right_edges);
    for (const EdgePixel& e : in.left_edges.edges) {
      SearchRequest q;
      q.origin_x = e.sx, q.origin_y = e.sy, q.dir_x = -1, q.dir_y = 0, q.t_min = 0, q.t_max = 64, q.gx = e.gx, q.gy = e.gy;
      in.requests.push_back(q);
    }
  }
  return in;
}

enum class Stage { edges, distance, search };

void BM_Stage(benchmark::State& state, Stage stage, const std::string& backend_name) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const StageInput& in = stage_input(w, h);
  std::unique_ptr<Backend> backend;
  try {
    backend = make_named_backend(backend_name);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  EdgeMap map;
  DistanceField field;
  std::vector<SearchResult> results;
  std::vector<float> listed;
  SearchParams search = DetectorConfig{}.search;
  search.max_listed = DetectorConfig{}.stereo_max_listed;
  // What a stage reads is the backend's own map, as in the detector (its device copy for OpenCL).
  EdgeMap own;
  backend->edges(stage == Stage::search ? in.right : in.left, in.plan, own);
  for (auto _ : state) {
    switch (stage) {
      case Stage::edges: backend->edges(in.left, in.plan, map); break;
      case Stage::distance: backend->distance(own, {3}, field); break;
      case Stage::search: backend->search(own, in.requests, search, results, &listed); break;
    }
  }
  state.counters["edges"] = static_cast<double>(in.left_edges.edges.size());
  state.SetLabel(backend->device());
}

// Registered at start-up: the simd copies are those this CPU runs.
const bool registered = [] {
  const std::vector<std::string> backends = backends_here();
  const std::pair<const char*, Stage> stages[] = {{"edges", Stage::edges}, {"distance", Stage::distance}, {"search", Stage::search}};
  for (const auto& [stage_name, stage] : stages)
    for (const std::string& b : backends)
      benchmark::RegisterBenchmark(("BM_Stage/" + std::string(stage_name) + "/" + b).c_str(), BM_Stage, stage, b)
          ->ArgNames({"w", "h"})
          ->Args({640, 480})
          ->Args({1280, 720})
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  return true;
}();

}  // namespace
