// Speed of the tools in one binary: the renderer (the issue asks for a 640x480
// stereo frame under 1 s) and OpenCV StereoSGBM, the baseline every detector
// backend is compared with on the same frames.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <map>

#include "host/detector.hpp"
#include "host/gyro_bias.hpp"
#include "host/opencl/backend.hpp"
#include "tools/baseline/sgbm.hpp"
#include "tools/synth/render.hpp"
#include "tools/synth/scenes.hpp"
#include "tools/synth/sequence_writer.hpp"
#include "tools/synth/trajectory.hpp"

using namespace thinobs;

namespace {

struct Frame {
  cv::Mat1b left, right;
  Eigen::Isometry3d T_world_left = Eigen::Isometry3d::Identity();
};

// A rendered stereo frame of the cable scene at the given size.
Frame render_pair(int w, int h, synth::RenderOptions opt = {}) {
  const synth::SceneSpec spec = synth::make_scene("cable", 3, {});
  const synth::Trajectory path(spec.motion);
  const auto rig = synth::CameraRig::ground_robot(w, h);
  const double t = 1.0;
  const auto left = synth::render_view(spec.scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_left; }, t,
                                       opt, false);
  const auto right = synth::render_view(spec.scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_right(); },
                                        t, opt, false);
  return {synth::expose(left.radiance, 1.0, synth::Imaging{}, 1), synth::expose(right.radiance, 1.03, synth::Imaging{}, 2)};
}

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

// A short stereo sequence of the cable scene, rendered once per size.
const std::vector<Frame>& sequence(int w, int h) {
  static std::map<std::pair<int, int>, std::vector<Frame>> cache;
  auto& frames = cache[{w, h}];
  if (frames.empty()) {
    const synth::SceneSpec spec = synth::make_scene("cable", 3, {});
    const synth::Trajectory path(spec.motion);
    const auto rig = synth::CameraRig::ground_robot(w, h);
    for (int i = 0; i < 8; ++i) {
      const double t = 1.0 + i / 20.0;
      const auto l = synth::render_view(spec.scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_left; }, t, {}, false);
      const auto r = synth::render_view(spec.scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_right(); }, t, {}, false);
      frames.push_back({synth::expose(l.radiance, 1.6, synth::Imaging{}, 2 * i), synth::expose(r.radiance, 1.6 * 1.03, synth::Imaging{}, 2 * i + 1),
                        path.T_world_body(t) * rig.T_body_left});
    }
  }
  return frames;
}

// The whole detector on one backend, in its steady state: after a first pass
// over the 8 frames (the first frame settles its thresholds, buffers grow),
// the frames are processed back and forth (the robot backing up on the way
// back), one FrameResult reused as a robot's loop would; time per frame. Mono
// gets the true motion as its odometry prior, as odom0 would give it.
void BM_Detector(benchmark::State& state, const std::string& backend, bool profile = false) {
  // Profiling makes the OpenCL queue record every command's device time.
  if (profile) setenv(kProfileVariable, "1", 1);
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const auto& frames = sequence(w, h);
  const RectifiedGeometry g = synth::CameraRig::ground_robot(w, h).geometry();
  DetectorConfig config;
  config.backend = backend;
  config.mode = state.range(2) ? Mode::mono : Mode::stereo;
  Detector det(config, g);
  if (profile) unsetenv(kProfileVariable);
  if (det.backend().name() != backend) state.SkipWithError(("no " + backend + " backend here").c_str());
  FrameResult r;
  Timestamp t = 0;
  std::size_t previous = 0;
  const auto step = [&](std::size_t i) {
    StereoInput in;
    in.t = t += 50'000'000;
    in.left = frames[i].left;
    if (config.mode == Mode::stereo) in.right = frames[i].right;
    if (config.mode == Mode::mono) {
      in.prior.emplace().source = MotionPrior::Source::odometry;
      in.prior->T_new_current = frames[i].T_world_left.inverse() * frames[previous].T_world_left;
    }
    det.process(in, r);
    previous = i;
  };
  for (std::size_t i = 0; i < frames.size(); ++i) step(i);
  const std::vector<DeviceTime> warm = opencl_device_times(det.backend());
  StageTimes sum;
  double edges = 0;
  std::int64_t processed = 0;
  bool backwards = true;
  for (auto _ : state) {
    for (std::size_t k = 1; k < frames.size(); ++k) {
      step(backwards ? frames.size() - 1 - k : k);
      sum.edges += r.ms.edges, sum.distance += r.ms.distance, sum.tracking += r.ms.tracking;
      sum.mapping += r.ms.mapping, sum.temporal += r.ms.temporal, sum.stereo += r.ms.stereo;
      sum.labelling += r.ms.labelling;
      edges += static_cast<double>(r.edges.size());
      ++processed;
    }
    backwards = !backwards;
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(processed), benchmark::Counter::kIsRate);
  const double n = static_cast<double>(processed);
  // The host part (the 3 ms): tracking, propagation, labelling.
  state.counters["host_ms"] = (sum.tracking + sum.mapping + sum.labelling) / n;
  // Per stage, so that the slowest is plain to see.
  state.counters["edges_ms"] = sum.edges / n;
  state.counters["distance_ms"] = sum.distance / n;
  state.counters["track_ms"] = sum.tracking / n;
  state.counters["propagate_ms"] = sum.mapping / n;
  state.counters["temporal_ms"] = sum.temporal / n;
  state.counters["stereo_ms"] = sum.stereo / n;
  state.counters["label_ms"] = sum.labelling / n;
  state.counters["edges"] = edges / processed;
  // Device time per frame of each OpenCL kernel and transfer: the rest of a
  // stage's time is launches, waits and host glue.
  for (const DeviceTime& d : opencl_device_times(det.backend())) {
    double before = 0;
    for (const DeviceTime& e : warm)
      if (e.what == d.what) before = e.ms;
    std::string name = "cl_" + d.what + "_ms";
    std::replace(name.begin(), name.end(), ' ', '_');
    state.counters[name] = (d.ms - before) / n;
  }
  // The process's peak so far (rendering included): run one size alone for its own peak.
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
}
void detector_sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"w", "h", "mono"})->Args({640, 480, 0})->Args({1280, 720, 0})->Args({640, 480, 1})->Args({1280, 720, 1});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK_CAPTURE(BM_Detector, ref, std::string("ref"))->Apply(detector_sizes);
BENCHMARK_CAPTURE(BM_Detector, simd, std::string("simd"))->Apply(detector_sizes);
BENCHMARK_CAPTURE(BM_Detector, opencl, std::string("opencl"))->Apply(detector_sizes);
BENCHMARK_CAPTURE(BM_Detector, opencl_profiled, std::string("opencl"), true)
    ->ArgNames({"w", "h", "mono"})
    ->Args({640, 480, 0})
    ->Args({1280, 720, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

// One frame of the gyro-bias filter with gravity (host/gyro_bias.cpp), part
// of the host's tracking time on a robot with odometry and an IMU (the
// detector runs above have no priors). A robot at rest: every frame's
// gravity and edge observations agree, and all of them are taken.
void BM_GyroBiasUpdate(benchmark::State& state) {
  GyroBias g{TrackerParams{}};
  MotionPrior raw;
  raw.source = MotionPrior::Source::odometry;
  raw.gyro = true;
  raw.up_current = Eigen::Vector3d(0, -1, 0.01).normalized();
  TrackResult tracked;
  tracked.T_new_current = raw.T_new_current;
  tracked.covariance = 1e-7 * Eigen::Matrix<double, 6, 6>::Identity();
  for (auto _ : state) {
    g.update(raw, 0.05, &tracked);
    benchmark::DoNotOptimize(g.rate_error());
  }
}
BENCHMARK(BM_GyroBiasUpdate)->Unit(benchmark::kMicrosecond)->UseRealTime();

BENCHMARK_MAIN();
