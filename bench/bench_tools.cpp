// Speed of the tools: the renderer (a 640x480 stereo frame under 1 s) and
// OpenCV StereoSGBM, the baseline every detector backend is compared with on
// the same frames.
#include <benchmark/benchmark.h>

#include "bench/frames.hpp"
#include "tools/baseline/sgbm.hpp"
#include "tools/synth/scenes.hpp"
#include "tools/synth/trajectory.hpp"

using namespace thinobs;
using thinobs::bench::Frame;
using thinobs::bench::render_pair;

namespace {

void BM_RenderStereoFrame(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const synth::SceneSpec spec = synth::make_scene("cable", 3, {});
  const synth::Trajectory path(spec.motion);
  const auto rig = synth::CameraRig::ground_robot(w, h);
  synth::RenderOptions opt;
  opt.motion_blur = state.range(2) != 0;
  for (auto _ : state) {
    const auto left = synth::render_view(spec.scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_left; },
                                         1.0, opt, true);
    const auto right = synth::render_view(
        spec.scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_right(); }, 1.0, opt, false);
    benchmark::DoNotOptimize(left.radiance.data);
    benchmark::DoNotOptimize(right.radiance.data);
  }
}
BENCHMARK(BM_RenderStereoFrame)->Args({640, 480, 0})->Args({640, 480, 1})->Args({1280, 720, 0})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StereoSGBM(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const Frame f = render_pair(w, h);
  const auto sgbm = baseline::make_sgbm(w, state.range(2) != 0);
  for (auto _ : state) {
    const cv::Mat1f d = baseline::sgbm_disparity(*sgbm, f.left, f.right);
    benchmark::DoNotOptimize(d.data);
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StereoSGBM)
    ->ArgNames({"w", "h", "3way"})
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Args({1280, 720, 0})
    ->Args({1280, 720, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
