// Speed of the whole detector per backend and size, with each stage's share,
// and of the host's gyro-bias filter.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "bench/frames.hpp"
#include "bench/timeline.hpp"
#include "host/build_config.hpp"
#include "host/estimation/gyro_bias.hpp"
#include "host/pipeline/detector.hpp"
#include "kernels/backend.hpp"
#include "tools/synth/sequence_writer.hpp"

using namespace thinobs;
using thinobs::bench::sequence;

namespace {

// Each OpenCL kernel's and transfer's device time so far (none without OpenCL).
std::vector<DeviceTime> device_times(const Backend& backend) {
#if THINOBS_WITH_OPENCL
  return opencl_device_times(backend);
#else
  (void)backend;
  return {};
#endif
}

// A timeline of a few more frames (bench/timeline.hpp): the device's busy
// share as counters and, with $THINOBS_BENCH_TIMELINE naming a folder, the
// trace, its picture and its steps there (timeline_WxH_stereo.json, .png, .csv).
template <class Step>
void timeline_of_frames(const Step& step, std::size_t frames, benchmark::State& state) {
  timeline::start();
  for (std::size_t k = 1; k < std::min<std::size_t>(frames, 4); ++k) step(k);
  const std::vector<timeline::Span> spans = timeline::stop();
  const bench::DeviceShare share = bench::device_share(spans);
  state.counters["cl_busy_pct"] = share.frame_ms > 0 ? 100 * share.busy_ms / share.frame_ms : 0;
  state.counters["cl_idle_ms"] = share.frame_ms - share.busy_ms;
  const char* folder = std::getenv("THINOBS_BENCH_TIMELINE");
  if (!folder || !*folder) return;
  const std::string name = "timeline_" + std::to_string(state.range(0)) + "x" + std::to_string(state.range(1)) +
                           (state.range(2) ? "_mono" : "_stereo");
  std::filesystem::create_directories(folder);
  bench::write_trace(spans, std::filesystem::path(folder) / (name + ".json"));
  bench::draw_timeline(spans, std::filesystem::path(folder) / (name + ".png"));
  bench::write_step_table(spans, std::filesystem::path(folder) / (name + ".csv"));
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
  const std::vector<DeviceTime> warm = device_times(det.backend());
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
  // The host part: tracking, propagation, labelling.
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
  for (const DeviceTime& d : device_times(det.backend())) {
    double before = 0;
    for (const DeviceTime& e : warm)
      if (e.what == d.what) before = e.ms;
    std::string name = "cl_" + d.what + "_ms";
    std::replace(name.begin(), name.end(), ' ', '_');
    state.counters[name] = (d.ms - before) / n;
  }
  if (profile) timeline_of_frames(step, frames.size(), state);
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
BENCHMARK_CAPTURE(BM_Detector, opencl_profiled, std::string("opencl"), true)->Apply(detector_sizes);

}  // namespace

// One frame of the gyro-bias filter with gravity (host/estimation/gyro_bias.cpp), part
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
