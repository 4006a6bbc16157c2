// What is particular to the OpenCL backend: choosing a device, falling back to
// simd, the build log, the kernels shaped for a GPU as well as for a CPU (also
// where linking has to cross many tiles), maps kept on the device (with their
// pixels there only, too), edges started and finished around other stages,
// none uploaded by the detector, empty images. Its equivalence with the reference: test_backend_equivalence.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <random>

#include "equivalence.hpp"
#include "kernels/backend.hpp"
#include "kernels/program.hpp"
#include "stages/timeline.hpp"

using namespace thinobs;
using namespace thinobs::test;

TEST(OpenCl, ListsAndChoosesDevices) {
  const auto devices = opencl::list_devices();
  ASSERT_FALSE(devices.empty()) << "no OpenCL device: tools/scripts/setup.sh installs pocl-opencl-icd";
  for (const auto& d : devices) std::cout << opencl::describe(d) << "\n";
  const auto& first = devices.front();
  const std::string by_number = std::to_string(first.platform) + ":" + std::to_string(first.index);
  EXPECT_EQ(opencl::choose_device(by_number).name, first.name);
  EXPECT_EQ(opencl::choose_device(std::to_string(first.platform)).platform, first.platform);
  EXPECT_EQ(opencl::choose_device(first.name.substr(0, 4)).platform_name, first.platform_name);  // a part, any case
  try {
    opencl::choose_device("no-such-device-anywhere");
    FAIL() << "an unknown device was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(first.name), std::string::npos) << "the error lists what exists: " << e.what();
  }
  EXPECT_THROW(opencl::choose_device("7:3"), std::runtime_error);
}

TEST(OpenCl, TheEnvironmentNamesTheDeviceWhenNoOptionDoes) {
  const auto devices = opencl::list_devices();
  ASSERT_FALSE(devices.empty());
  setenv(kDeviceVariable, "no-such-device-anywhere", 1);
  EXPECT_THROW(opencl::choose_device(""), std::runtime_error);
  EXPECT_NO_THROW(opencl::choose_device(devices.front().name));  // an option wins over the variable
  unsetenv(kDeviceVariable);
  EXPECT_NO_THROW(opencl::choose_device(""));
}

TEST(OpenCl, AnUnavailableDeviceFallsBackToSimdAndSaysSo) {
  std::vector<std::pair<Severity, std::string>> said;
  testing::internal::CaptureStderr();
  const auto b = make_backend("opencl", "no-such-device-anywhere",
                              [&](Severity s, const std::string& m) { said.emplace_back(s, m); });
  const auto quiet = make_backend("opencl", "no-such-device-anywhere");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "the library prints nothing itself";
  EXPECT_EQ(b->name(), "simd");
  EXPECT_EQ(quiet->name(), "simd");
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0].first, Severity::warning);
  EXPECT_NE(said[0].second.find("running on simd"), std::string::npos) << said[0].second;
  EXPECT_NE(said[0].second.find("no-such-device-anywhere"), std::string::npos) << said[0].second;
}

TEST(OpenCl, ABuildFailureCarriesTheBuildLog) {
  const auto device = opencl::choose_device("");
  const cl::Context context(device.device);
  const std::string broken = "#line 1 \"kernels/broken.cl\"\n__kernel void k(__global int* a) { a[0] = undefined_name; }\n";
  try {
    opencl::build_source(context, device, broken, "-cl-std=CL1.2");
    FAIL() << "a broken kernel built";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("did not build"), std::string::npos) << what;
    EXPECT_NE(what.find("undefined_name"), std::string::npos) << "the log names the error: " << what;
  }
  // The real kernels build, once for the process, with options from the device.
  const opencl::Program& p = opencl::program_for(device);
  EXPECT_EQ(&p, &opencl::program_for(device));
  EXPECT_NE(p.options.find("-DTILE_W=" + std::to_string(p.tile_w)), std::string::npos);
  std::cout << "built with: " << p.options << "\n";
}

TEST(OpenCl, HysteresisFollowsAWeakSpiralFromOneStrongEnd) {
  // A faint spiral, bright only at its outer end: linking must run its whole
  // length, through many tiles and back, pass after pass (the CPU shape's
  // tiles are 256x64: the spiral crosses 3 x 7 of them).
  cv::Mat1b img(480, 640, uchar(100));
  std::vector<cv::Point> spiral;
  for (double a = 0; a < 6 * 2 * CV_PI; a += 0.001) {
    const double r = 4 + 32 * a / (2 * CV_PI);
    spiral.emplace_back(320 + static_cast<int>(r * std::cos(a)), 240 + static_cast<int>(r * std::sin(a)));
  }
  const std::size_t bright = spiral.size() * 39 / 40;
  cv::polylines(img, std::vector<cv::Point>(spiral.begin(), spiral.begin() + bright + 1), false, cv::Scalar(130), 3);
  cv::polylines(img, std::vector<cv::Point>(spiral.begin() + bright, spiral.end()), false, cv::Scalar(250), 3);
  EdgeParams p;
  p.high_threshold = 30, p.low_threshold = 2;
  const auto ref = make_backend("ref");
  EdgeMap a;
  ref->edges(img, edge_plan(p), a);
  for (const auto shape : {opencl::KernelShape::cpu, opencl::KernelShape::gpu}) {
    EdgeMap b;
    make_opencl_backend("", shape)->edges(img, edge_plan(p), b);
    expect_equal_maps(a, b, shape == opencl::KernelShape::cpu ? "spiral, cpu shape" : "spiral, gpu shape");
  }
  EXPECT_GT(static_cast<int>(a.edges.size()), 20 * a.strong) << a.strong << " strong, " << a.edges.size() << " in all";
  EXPECT_GT(a.edges.size(), 3000u);  // both sides of 6 turns
}

TEST(OpenCl, TheKernelsShapedForAGpuOrANarrowerCpuEqualTheReferenceToo) {
  // PoCL's CPU device gets the cpu shape in Backends/Equivalence; here it
  // runs the shape a GPU gets (a pixel a work-item, hysteresis by work-groups)
  // and the cpu shape at half its vectors' width (a NEON core's) through
  // every stage, so that all three are tested where CI runs.
  const opencl::DeviceInfo device = opencl::choose_device("");
  const int lanes = opencl::program_for(device, opencl::KernelShape::cpu).pixels_per_item;
  EXPECT_EQ(opencl::program_for(device, opencl::KernelShape::cpu_narrow).pixels_per_item, std::max(2, lanes / 2));
  const auto ref = make_backend("ref");
  std::mt19937 rng(5);
  for (const auto shape : {opencl::KernelShape::gpu, opencl::KernelShape::cpu_narrow}) {
    const std::string shape_name = shape == opencl::KernelShape::gpu ? " gpu shape" : " narrow cpu shape";
    const auto cl = make_opencl_backend("", shape);
    for (const cv::Mat1b& img : test_images())
      for (const EdgeParams& p :
           {EdgeParams{}, with_thresholds(2, 1), with_thresholds(30, 6), with_boost_floor(with_thresholds(4, 2), 1.0)}) {
        EdgeMap a, b;
        ref->edges(img, edge_plan(p), a);
        cl->edges(img, edge_plan(p), b);
        expect_equal_maps(a, b, size_of(img) + shape_name);
        DistanceField da, db;
        ref->distance(a, {}, da);
        cl->distance(a, {}, db);
        EXPECT_EQ(cv::countNonZero(da.squared != db.squared), 0) << size_of(img) << shape_name;
        EXPECT_EQ(cv::countNonZero(da.nearest != db.nearest), 0) << size_of(img) << shape_name;
        if (a.edges.empty()) continue;
        std::vector<SearchResult> results;
        const std::vector<SearchRequest> requests = random_requests(a, 500, rng);
        for (const SearchParams& params : search_settings())
          expect_same_search(*ref, *cl, a, requests, size_of(img) + shape_name + " band " + std::to_string(params.row_band),
                             results, params);
      }
  }
}

TEST(OpenCl, WideGaussiansEqualTheReferenceInBothBlurs) {
  // The CPU shape blurs in one pass while both radii fit its ring
  // (opencl::Program::kMaxBlurRadius), in two beyond: sigma0 2.1 gives radii
  // 7 and 8 (the ring full, though a radius of 8 is 3 sigma or more, where
  // the outermost tap rounds to 0), 3.0 gives 9 and 12 (the two passes).
  const auto ref = make_backend("ref"), cpu = make_opencl_backend("", opencl::KernelShape::cpu);
  for (const double sigma0 : {2.1, 3.0})
    for (const cv::Mat1b& img : test_images()) {
      EdgeParams p;
      p.sigma0 = sigma0;
      const EdgePlan plan = edge_plan(p);
      const int radius0 = static_cast<int>(plan.taps0.size()) / 2, radius1 = static_cast<int>(plan.taps1.size()) / 2;
      if (sigma0 < 2.5) {
        EXPECT_EQ(radius1, opencl::Program::kMaxBlurRadius);
      } else {
        EXPECT_GT(radius0, opencl::Program::kMaxBlurRadius);
      }
      EdgeMap a, b;
      ref->edges(img, plan, a);
      cpu->edges(img, plan, b);
      expect_equal_maps(a, b, size_of(img) + " sigma0 " + std::to_string(sigma0));
    }
}

TEST(OpenCl, MapsKeptOnTheDeviceGiveWhatTheirHostCopiesGive) {
  // Maps the backend made stay on its device (12 of them): the distance
  // transform and the searches read them there. More maps than that, and one
  // changed by hand (its device tag reset), must read the host's copy.
  const auto ref = make_backend("ref"), cl = make_opencl_backend("");
  std::vector<EdgeMap> maps(14);
  for (std::size_t k = 0; k < maps.size(); ++k) {
    cl->edges(random_image(160 + static_cast<int>(k), 120, 30 + static_cast<unsigned>(k)), edge_plan({}), maps[k]);
    EXPECT_NE(maps[k].device_tag, 0u);
  }
  // Changed by hand, its size and ends kept: every other edge's gradient turned round.
  for (std::size_t i = 1; i + 1 < maps[3].edges.size(); ++i) maps[3].edges[i].gx *= -1, maps[3].edges[i].gy *= -1;
  maps[3].device_tag = 0;
  std::mt19937 rng(9);
  for (std::size_t k = 0; k < maps.size(); ++k) {
    EdgeMap& m = maps[k];
    DistanceField a, b;
    ref->distance(m, {}, a);
    cl->distance(m, {}, b);
    EXPECT_EQ(cv::countNonZero(a.nearest != b.nearest), 0) << "map " << k;
    std::vector<SearchResult> results;
    expect_same_search(*ref, *cl, m, random_requests(m, 300, rng), "map " + std::to_string(k), results);
  }
}

TEST(OpenCl, MapsWithTheirPixelsOnTheDeviceGiveWhatFullMapsGive) {
  // keep_pixels_on_device: the maps' mask and index are not read back. The
  // lists are the reference's; the distance transform and the searches
  // give the reference's results on the device's copies, on maps no longer
  // kept there (14 made, 12 kept) and in the other backends, which make
  // the pixels from the list.
  const auto ref = make_backend("ref"), simd = make_backend("simd"), cl = make_opencl_backend("");
  EXPECT_FALSE(ref->keep_pixels_on_device(true));
  EXPECT_FALSE(simd->keep_pixels_on_device(true));
  ASSERT_TRUE(cl->keep_pixels_on_device(true));
  std::vector<EdgeMap> maps(14), full(14);
  for (std::size_t k = 0; k < maps.size(); ++k) {
    const cv::Mat1b img = random_image(160 + static_cast<int>(k), 120, 50 + static_cast<unsigned>(k));
    cl->edges(img, edge_plan({}), maps[k]);
    ref->edges(img, edge_plan({}), full[k]);
    EXPECT_FALSE(maps[k].host_pixels);
    EXPECT_EQ(maps[k].mask.size(), full[k].mask.size());
    EdgeMap scratch;
    expect_equal_maps(full[k], with_host_pixels(maps[k], scratch),
                      "map " + std::to_string(k) + "'s pixels from its list");
  }
  std::mt19937 rng(13);
  for (std::size_t k = 0; k < maps.size(); ++k) {
    const std::string what = "map " + std::to_string(k) + (k < 2 ? " (no longer on the device)" : "");
    DistanceField expected;
    ref->distance(full[k], {}, expected);
    for (Backend* b : {cl.get(), ref.get(), simd.get()}) {
      DistanceField d;
      b->distance(maps[k], {}, d);
      EXPECT_EQ(cv::countNonZero(d.nearest != expected.nearest), 0) << what << " on " << b->name();
      EXPECT_EQ(cv::countNonZero(d.squared != expected.squared), 0) << what << " on " << b->name();
    }
    const std::vector<SearchRequest> requests = random_requests(full[k], 300, rng);
    std::vector<SearchResult> expected_results, results;
    ref->search(full[k], requests, {}, expected_results);
    for (Backend* b : {cl.get(), ref.get(), simd.get()}) {
      b->search(maps[k], requests, {}, results);
      ASSERT_EQ(results.size(), expected_results.size());
      for (std::size_t i = 0; i < results.size(); ++i)
        ASSERT_TRUE(results[i].count == expected_results[i].count && results[i].mean_t == expected_results[i].mean_t &&
                    results[i].variance == expected_results[i].variance)
            << what << " on " << b->name() << ", request " << i;
    }
  }
  // Asked for the pixels again, it reads them back.
  EXPECT_FALSE(cl->keep_pixels_on_device(false));
  EdgeMap again;
  cl->edges(random_image(160, 120, 50), edge_plan({}), again);
  EXPECT_TRUE(again.host_pixels);
  expect_equal_maps(full[0], again, "with the pixels read back");
}

TEST(OpenCl, TheDetectorUploadsNoMapItsBackendMade) {
  // Every map the detector searches or transforms was made by its backend
  // and still on the device: the right view, and the earlier frame the
  // temporal search looks back to (up to 8 frames in stereo, 10 in mono). Seen in
  // the profile: no command wrote an edge map.
  const Sequence seq = Sequence::open(generated("cable", 30));
  const MotionPriorSource priors = test::priors_of(seq);
  for (const Mode mode : {Mode::stereo, Mode::mono}) {
    DetectorConfig config;
    config.backend = "opencl";
    config.mode = mode;
    setenv(kProfileVariable, "1", 1);
    Detector det(config, seq.geometry());
    unsetenv(kProfileVariable);
    ASSERT_EQ(det.backend().name(), "opencl");
    FrameResult r;
    std::optional<Timestamp> previous;
    for (std::size_t i = 0; i < seq.frame_count(); ++i) {
      const auto frame = seq.load(i);
      ASSERT_TRUE(frame) << "frame " << i;
      StereoInput in;
      in.t = frame->t, in.left = frame->left;
      if (mode == Mode::stereo) in.right = frame->right;
      if (previous) in.prior = priors.between(*previous, frame->t);
      det.process(in, r);
      previous = frame->t;
    }
    long searches = 0;
    for (const DeviceTime& d : opencl_device_times(det.backend())) {
      EXPECT_NE(d.what, "write edge map") << (mode == Mode::mono ? "mono: " : "stereo: ") << d.commands << " uploads";
      if (d.what == "search_segments") searches = d.commands;
    }
    EXPECT_GE(searches, 25);  // in mono, the temporal search in nearly every frame
  }
}

TEST(OpenCl, EdgesStartedAndFinishedAroundOtherStagesEqualTheReference) {
  // The detector starts the right view's edges, runs the left's distance
  // transform and a search meanwhile, and finishes them for the stereo
  // search; the image may be gone by then. Both shapes, low thresholds
  // included (more hysteresis rounds than the first).
  const auto ref = make_backend("ref");
  std::mt19937 rng(11);
  for (const auto shape : {opencl::KernelShape::cpu, opencl::KernelShape::gpu}) {
    const std::string shape_name = shape == opencl::KernelShape::cpu ? " cpu shape" : " gpu shape";
    const auto cl = make_opencl_backend("", shape);
    const std::vector<cv::Mat1b> images = test_images();
    for (std::size_t k = 0; k + 1 < images.size(); ++k)
      for (const EdgeParams& p : {EdgeParams{}, with_thresholds(2, 1)}) {
        const EdgePlan plan = edge_plan(p);
        EdgeMap left, started, expected;
        cl->edges(images[k], plan, left);
        cv::Mat1b view = images[k + 1].clone();
        cl->start_edges(view, plan, started);
        view.setTo(0);
        DistanceField field;
        cl->distance(left, {}, field);
        if (!left.edges.empty()) {
          std::vector<SearchResult> results;
          const std::string what = size_of(images[k]) + shape_name;
          expect_same_search(*ref, *cl, left, random_requests(left, 200, rng), what, results);
        }
        cl->finish_edges(started);
        ref->edges(images[k + 1], plan, expected);
        expect_equal_maps(expected, started, size_of(images[k + 1]) + " started and finished," + shape_name);
      }
    // A second start drops an unfinished one, which can then not be finished.
    EdgeMap dropped, second, expected;
    cl->start_edges(images[0], edge_plan({}), dropped);
    cl->start_edges(images[1], edge_plan({}), second);
    cl->finish_edges(second);
    ref->edges(images[1], edge_plan({}), expected);
    expect_equal_maps(expected, second, "after a dropped start," + shape_name);
    EXPECT_THROW(cl->finish_edges(dropped), std::logic_error);
  }
}

TEST(OpenCl, AnEmptyImageGivesEmptyOutputs) {
  const auto cl = make_opencl_backend("");
  EdgeMap e;
  cl->edges(cv::Mat1b(), edge_plan({}), e);
  EXPECT_TRUE(e.edges.empty());
  EXPECT_EQ(e.mask.total(), 0u);
  DistanceField d;
  cl->distance(e, {}, d);
  EXPECT_EQ(d.nearest.total(), 0u);
}

TEST(OpenCl, TheTimelineHoldsEachFramesStepsAndItsDeviceCommandsInsideIt) {
  // stages/timeline.hpp, as the bench records it: the device's commands
  // moved onto the host's clock fall inside the frames they ran in.
  const Sequence seq = Sequence::open(generated("cable", 30));
  DetectorConfig config;
  config.backend = "opencl";
  setenv(kProfileVariable, "1", 1);
  Detector det(config, seq.geometry());
  unsetenv(kProfileVariable);
  ASSERT_EQ(det.backend().name(), "opencl");
  FrameResult r;
  const auto process = [&](std::size_t i) {
    const auto frame = seq.load(i);
    ASSERT_TRUE(frame) << "frame " << i;
    StereoInput in;
    in.t = frame->t, in.left = frame->left, in.right = frame->right;
    det.process(in, r);
  };
  process(0);
  timeline::record("host", "not recorded", timeline::Clock::now(), timeline::Clock::now());
  timeline::start();
  for (std::size_t i = 1; i < 4; ++i) process(i);
  const std::vector<timeline::Span> spans = timeline::stop();
  std::vector<timeline::Span> frames;
  int steps = 0, commands = 0;
  for (const timeline::Span& s : spans) {
    EXPECT_NE(s.what, "not recorded");
    EXPECT_LE(s.begin, s.end) << s.what;
    if (s.lane == "frame") frames.push_back(s);
    steps += s.lane == "host", commands += s.lane == "device";
  }
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_GE(steps, 3 * 8);  // edges of both views, distance, tracking, propagation, temporal, stereo, labelling
  EXPECT_GE(commands, 3 * 20);
  // The clocks are joined at each stage's last read, which returns after the
  // device finished it: every command lies inside a frame (a millisecond's slack).
  const auto slack = std::chrono::milliseconds(1);
  for (const timeline::Span& s : spans) {
    if (s.lane == "frame") continue;
    const bool inside = std::any_of(frames.begin(), frames.end(), [&](const timeline::Span& f) {
      return s.begin >= f.begin - slack && s.end <= f.end + slack;
    });
    EXPECT_TRUE(inside) << s.lane << " " << s.what;
  }
}
