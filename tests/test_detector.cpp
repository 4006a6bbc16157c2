// The detector end to end on a generated sequence (the default backend, simd).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>

#include "fixtures.hpp"
#include "host/build_config.hpp"
#include "host/io/csv.hpp"
#include "tools/console.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/io/pfm.hpp"
#include "tools/io/results.hpp"
#include "tools/run.hpp"

using namespace thinobs;
namespace fs = std::filesystem;

namespace {

// A 12 mm dark pole ahead: vertical edges, which stereo and forward motion both see well.
fs::path pole_sequence() {
  synth::SynthOptions o;
  o.scene = "pole";
  o.seed = 14;
  o.width = 320, o.height = 240;
  o.variant.speed = 0.45;
  o.variant.thickness_mm = 12;
  o.variant.contrast = synth::Contrast::dark;
  return test::generated(o, "pole_12mm_dark_320x240_14");
}

// A dark cable across the path at 320x240.
synth::SynthOptions dark_cable(unsigned seed, double speed, double thickness_mm) {
  synth::SynthOptions o;
  o.scene = "cable";
  o.seed = seed;
  o.width = 320, o.height = 240;
  o.variant.speed = speed;
  o.variant.thickness_mm = thickness_mm;
  o.variant.contrast = synth::Contrast::dark;
  return o;
}

// A corridor papered with real photographs (tiled: a repeated texture),
// nothing in the volume but its walls, the robot's stops, turns and reversing given.
synth::SynthOptions photo_corridor(int width, int height, std::vector<synth::MotionEvent> events) {
  synth::SynthOptions o;
  o.scene = "corridor";
  o.seed = 211;
  o.width = width, o.height = height;
  o.variant.speed = 0.5;
  o.variant.photos = {(test::data_dir() / "middlebury-aloe" / "aloeL.jpg").string(),
                      (test::data_dir() / "euroc-v1-01-excerpt/mav0/cam0/data/1403715273262142976.png").string()};
  o.variant.events = std::move(events);
  return o;
}

// The Middlebury Aloe pair, a single real frame, and its rectified geometry (false: not read).
bool aloe_pair(StereoInput& in, RectifiedGeometry& g) {
  const std::string dir = std::string(THINOBS_TEST_DATA) + "/middlebury-aloe/";
  in.left = cv::imread(dir + "aloeL.jpg", cv::IMREAD_GRAYSCALE);
  in.right = cv::imread(dir + "aloeR.jpg", cv::IMREAD_GRAYSCALE);
  if (in.left.empty() || in.right.empty()) return false;
  g.width = in.left.cols, g.height = in.left.rows, g.fx = g.fy = 3740, g.cx = (g.width - 1) / 2.0,
  g.cy = (g.height - 1) / 2.0, g.baseline = 0.16;
  return true;
}

}  // namespace

TEST(Detector, PoleGetsAccurateDepthsAndAnAlarmBeforeItIsReached) {
  const fs::path seq_dir = pole_sequence();
  const Sequence seq = Sequence::open(seq_dir);
  const fs::path out = test::scratch("det_pole_run");
  EXPECT_EQ(cli::run_detector(seq, out, {}), static_cast<int>(seq.frame_count()));
  const auto j = eval::to_json(eval::evaluate_run(seq_dir, out));
  EXPECT_GT(j["completeness"]["3"].get<double>(), 0.5) << j.dump();
  EXPECT_LT(j["depth"]["obstacle"]["median"].get<double>(), 1.0);
  EXPECT_LT(j["depth"]["background"]["median"].get<double>(), 1.5);
  EXPECT_EQ(j["alarms"]["collisions"].get<int>(), 0);
  EXPECT_GT(j["labels"]["precision"].get<double>(), 0.8);
  // The alarm comes while the pole is still ahead, beyond the volume's near end.
  ASSERT_FALSE(j["alarms"]["first_alarm_m"].is_null());
  EXPECT_GT(j["alarms"]["first_alarm_m"].get<double>(), seq.volume()->z_min);
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  // Most of a frame's edges are propagated, and most of those measured again.
  std::ifstream in(out / "summary.json");
  const auto stereo = nlohmann::json::parse(in)["stereo_edges_per_frame"];
  ASSERT_TRUE(stereo.is_object());
  double new_edges = 0, propagated = 0;
  for (const auto& [outcome, count] : stereo["new"].items()) new_edges += count.get<double>();
  for (const auto& [outcome, count] : stereo["propagated"].items()) propagated += count.get<double>();
  EXPECT_GT(propagated, new_edges);
  EXPECT_GT(stereo["propagated"]["measured"].get<double>(), 0.5 * propagated);
}

// summary.json says which build ran, with what configuration, and how each
// stage's time spread over the frames.
TEST(Detector, TheSummaryNamesTheBuildTheConfigurationAndEachStagesSpread) {
  const Sequence seq = Sequence::open(test::data_dir() / "euroc-v1-01-excerpt");
  const fs::path out = test::scratch("det_summary_build");
  cli::RunOptions o;
  o.config.labels.t_th = 3;  // not the default: the summary must hold the configuration used
  ASSERT_GT(cli::run_detector(seq, out, o), 0);
  std::ifstream in(out / "summary.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("version").get<std::string>(), THINOBS_VERSION);
  EXPECT_FALSE(j.at("commit").get<std::string>().empty());
  EXPECT_EQ(j.at("configuration").at("labels").at("t_th").get<int>(), 3);
  EXPECT_EQ(j.at("configuration").at("mode").get<std::string>(), "stereo");
  for (const char* stage : {"edges", "distance", "tracking", "stereo", "total"}) {
    const auto& s = j.at("ms_spread").at(stage);
    EXPECT_LE(s.at("median").get<double>(), s.at("p95").get<double>()) << stage;
    EXPECT_LE(s.at("p95").get<double>(), s.at("max").get<double>()) << stage;
  }
  EXPECT_GT(j.at("ms_spread").at("total").at("median").get<double>(), 0);
}

TEST(Detector, NoAlarmInTheObstacleFreeCorridor) {
  // Walls, floor, boxes along the sides, nothing thin ahead: every alarm would be false.
  const fs::path seq_dir = test::generated("corridor", 60);
  const Sequence seq = Sequence::open(seq_dir);
  const fs::path out = test::scratch("det_corridor_run");
  EXPECT_EQ(cli::run_detector(seq, out, {}), static_cast<int>(seq.frame_count()));
  // Stricter than EVAL.md's false-alarm rate, which leaves out frames with
  // walls nearer than z_max + 0.25 m: no vision alarm while nothing is in S.
  const auto results = csv::read_result_frames(out / "frames.csv", stderr_reporter());
  ASSERT_EQ(results.size(), seq.gt_frames().size());
  int empty = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (seq.gt_frames()[i].anything_in_volume) continue;
    ++empty;
    EXPECT_FALSE(results[i].vision_alarm) << "frame " << i << ": " << results[i].n_obstacle_edges << " obstacle edges";
  }
  EXPECT_GT(empty, 40);
}

TEST(Detector, AHorizontalCableIsAlarmedAllTheWayIn) {
  // A 5 mm cable across the path near the camera's height: its edges lie
  // along the rows. Searched on the rows beside too, each crossing was
  // extrapolated along the edge to far-apart places: no stereo measurement,
  // and (at 12,000 edges) the alarm came in 79 % of the frames with the
  // cable inside S.
  const fs::path seq_dir = test::generated(dark_cable(8, 0.5, 5), "cable_5mm_dark_320x240_8");
  const fs::path out = test::scratch("det_cable_run");
  cli::run_detector(Sequence::open(seq_dir), out, {});
  const auto j = eval::to_json(eval::evaluate_run(seq_dir, out));
  EXPECT_EQ(j["alarms"]["collisions"].get<int>(), 0);
  EXPECT_GT(j["alarms"]["hit_rate"].get<double>(), 0.95) << j.dump();
}

TEST(Detector, MonoWithOdometryAlarmsBeforeThePole) {
  // One camera: depths from the temporal search alone, metric through odom0.
  const fs::path seq_dir = pole_sequence();
  const Sequence seq = Sequence::open(seq_dir);
  const fs::path out = test::scratch("det_pole_mono_run");
  cli::RunOptions mono;
  mono.config.mode = Mode::mono;
  EXPECT_EQ(cli::run_detector(seq, out, mono), static_cast<int>(seq.frame_count()));
  const auto j = eval::to_json(eval::evaluate_run(seq_dir, out));
  EXPECT_EQ(j["alarms"]["collisions"].get<int>(), 0) << j.dump();
  ASSERT_FALSE(j["alarms"]["first_alarm_m"].is_null());
  EXPECT_GT(j["alarms"]["first_alarm_m"].get<double>(), seq.volume()->z_min);
  // Depths from motion alone are vaguer than stereo's, but what it labels is right.
  EXPECT_GT(j["labels"]["precision"].get<double>(), 0.8);
  EXPECT_LT(j["depth"]["background"]["median"].get<double>(), 1.5);
}

TEST(Detector, LearnsTheGyroBiasAndTracksTheTrueRotation) {
  // The pole sequence's gyro with 0.02 rad/s more bias about every axis (1.7
  // mrad a frame, seven times the prior's sigma once a bias is learnt): after
  // a second of frames the tracked rotation is nearer the true one than the
  // gyro's, and nearer with the bias learnt than without.
  const Sequence seq = Sequence::open(pole_sequence());
  const RectifiedGeometry& g = seq.geometry();
  const MotionPriorSource priors = test::priors_of(seq);
  const Eigen::Vector3d extra_bias = Eigen::Vector3d::Constant(0.02);
  const auto mean_error_late = [&](const DetectorConfig& config, double& gyro_error) {
    Detector det(config, g);
    double tracked = 0, gyro = 0;
    int n = 0;
    for (std::size_t i = 0; i < seq.frame_count(); ++i) {
      const auto frame = seq.load(i);
      StereoInput in;
      in.t = frame->t, in.left = frame->left, in.right = frame->right;
      if (i > 0) {
        in.prior = priors.between(seq.timestamp(i - 1), frame->t);
        const double dt = (frame->t - seq.timestamp(i - 1)) * 1e-9;
        in.prior->T_new_current.linear() = exp_rotation(extra_bias * dt) * in.prior->T_new_current.linear();
      }
      const FrameResult r = det.process(in);
      if (i < 20) continue;
      const Eigen::Matrix3d R_true = test::truth(seq, seq.timestamp(i - 1), frame->t).linear();
      tracked += log_rotation(r.T_new_previous.linear() * R_true.transpose()).norm();
      gyro += log_rotation(in.prior->T_new_current.linear() * R_true.transpose()).norm();
      ++n;
    }
    gyro_error = gyro / n;
    return tracked / n;
  };
  // Without the extra bias the tracked rotation is 0.15 mrad off a frame,
  // the gyro's 0.18; with it, the gyro's 1.6, the tracked 0.6 with the bias
  // learnt and 0.9 without (the prior, loosened by the frames, lets the
  // edges pull it part of the way).
  double gyro_error = 0, unused = 0;
  const double learnt = mean_error_late(DetectorConfig{}, gyro_error);
  DetectorConfig no_estimate;
  no_estimate.tracker.learn_gyro_bias = 0;
  const double unlearnt = mean_error_late(no_estimate, unused);
  EXPECT_GT(gyro_error, 1.5e-3);
  EXPECT_LT(learnt, 0.5 * gyro_error);
  EXPECT_LT(learnt, 0.8 * unlearnt);
}

TEST(Detector, ConfirmedEdgesCarryThePoseAndTheRestFillIn) {
  const fs::path seq_dir = pole_sequence();
  const Sequence seq = Sequence::open(seq_dir);
  const auto motion = [&](int min_frames, const std::string& name) {
    cli::RunOptions o;
    o.config.track_min_frames = min_frames;
    const fs::path out = test::scratch(name);
    cli::run_detector(seq, out, o);
    std::ifstream in(out / "summary.json");
    return nlohmann::json::parse(in)["motion"];
  };
  const auto all = motion(0, "det_confirmed_0"), confirmed = motion(2, "det_confirmed_2"),
             none = motion(1000, "det_confirmed_none");
  std::printf("step error: all edges %.4f, confirmed first %.4f\n", all["step_translation_error_share"].get<double>(),
              confirmed["step_translation_error_share"].get<double>());
  // With no edge confirmed the others fill the whole budget: the same edges as with no preference.
  EXPECT_EQ(none.dump(), all.dump());
  EXPECT_LT(confirmed["step_translation_error_share"].get<double>(), all["step_translation_error_share"].get<double>());
}

TEST(Detector, SummaryGivesThePriorsAloneDriftBesideTheTracked) {
  // summary.json's prior_end_drift_share is the drift of odometry and the
  // gyro alone: a run whose tracker holds every prior has it as its own
  // drift, and the tracker's settings do not move it. (The sequence's last
  // step has no odometry: the two fill it the same way, by completed_prior.)
  const Sequence seq = Sequence::open(pole_sequence());
  const auto motion = [&](const cli::RunOptions& o, const std::string& name) {
    const fs::path out = test::scratch(name);
    cli::run_detector(seq, out, o);
    std::ifstream in(out / "summary.json");
    return nlohmann::json::parse(in)["motion"];
  };
  cli::RunOptions held;
  TrackerParams& t = held.config.tracker;
  t.learn_gyro_bias = 0, t.gyro_bias_sigma = 0;
  t.gyro_rotation_sigma = t.prior_rotation_sigma = 1e-7;
  t.prior_translation_sigma = t.prior_along_track_sigma = t.guess_translation_sigma = 1e-6;
  const auto tracked = motion({}, "det_prior_drift_tracked"), priors = motion(held, "det_prior_drift_held");
  const double alone = priors["prior_end_drift_share"].get<double>();
  std::printf("end drift: tracked %.4f, priors alone %.4f\n", tracked["end_drift_share"].get<double>(), alone);
  EXPECT_GT(alone, 0.0);
  EXPECT_NEAR(priors["end_drift_share"].get<double>(), alone, 1e-6);
  EXPECT_EQ(tracked["prior_end_drift_share"].get<double>(), alone);
  EXPECT_EQ(tracked["prior_steps_without_odometry"].get<int>(), priors["prior_steps_without_odometry"].get<int>());
}

TEST(Detector, FollowsAnApproachingPoleNearerThanTheNewEdgesRange) {
  // The pole comes to 0.64 m; at 320x240 a new edge's row search ends at
  // 32 px, 0.94 m on this rig. Its pixels beyond that keep their depth from
  // the stereo search around the depth they had.
  const fs::path seq_dir = pole_sequence();
  const Sequence seq = Sequence::open(seq_dir);
  const fs::path out = test::scratch("det_pole_near");
  cli::run_detector(seq, out, {});
  const double new_edge_range = 32;  // 64 px at 640 wide, the range new edges once searched
  const ResultFiles files{out};
  std::vector<double> errors, sigmas;
  for (const GroundTruthFrame& f : seq.gt_frames()) {
    const cv::Mat1f gt = pfm::read(seq.gt_disparity_file(f.t)), found = pfm::read(files.disparity(f.t)),
                    sigma = pfm::read(files.sigma(f.t));
    const cv::Mat1b pole = cv::imread(seq.gt_obstacle_file(f.t).string(), cv::IMREAD_GRAYSCALE);
    for (int y = 0; y < gt.rows; ++y)
      for (int x = 0; x < gt.cols; ++x)
        if (pole(y, x) && gt(y, x) > new_edge_range + 2 && std::isfinite(found(y, x)))
          errors.push_back(std::abs(found(y, x) - gt(y, x))), sigmas.push_back(sigma(y, x));
  }
  ASSERT_GT(errors.size(), 200u) << "pole pixels with a disparity beyond " << new_edge_range << " px";
  std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
  std::sort(errors.begin(), errors.end());
  std::printf("%zu pole pixels beyond %.0f px: median error %.2f px p75 %.2f p90 %.2f, median sigma %.2f px\n",
              errors.size(), new_edge_range, errors[errors.size() / 2], errors[errors.size() * 3 / 4],
              errors[errors.size() * 9 / 10], sigmas[sigmas.size() / 2]);
  // Left to the temporal search (forward motion: little parallax), the same
  // pixels had a median error of 0.44 px, 2.65 px at the 90th percentile.
  EXPECT_LT(errors[errors.size() / 2], 0.5);
  EXPECT_LT(errors[errors.size() * 9 / 10], 1.0);
}

TEST(Detector, MonoRefusesASequenceWithoutOdometry) {
  // The EuRoC excerpt has an IMU but no odom0: no metric scale for one camera.
  const Sequence seq = Sequence::open(test::data_dir() / "euroc-v1-01-excerpt");
  cli::RunOptions mono;
  mono.config.mode = Mode::mono;
  try {
    cli::run_detector(seq, test::scratch("det_mono_refused"), mono);
    FAIL() << "mono mode ran without odometry";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("odom0"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(test::scratch("det_mono_refused") / "frames.csv")) << "refused before any work";
}

TEST(Detector, FirstFrameHasAboutTheTargetEdgeCount) {
  // The threshold controller works frame to frame; on the first frame the
  // detector repeats it on the same image, so that a single frame (a real
  // picture, here the Middlebury Aloe pair) does not get 4x its edges.
  StereoInput in;
  RectifiedGeometry g;
  ASSERT_TRUE(aloe_pair(in, g));
  Detector det(DetectorConfig{}, g);
  const FrameResult r = det.process(in);
  const double target = DetectorConfig{}.threshold.target_edges * (double(g.width) * g.height / (640.0 * 480.0));
  EXPECT_GT(r.edges.size(), 0.8 * target);
  EXPECT_LT(r.edges.size(), 1.25 * target);
}

TEST(Detector, CountsWhatTheStereoSearchGaveEachEdge) {
  // The Aloe pair twice, as a robot standing still sees it: the first frame's
  // edges are all new, and its depths are all the stereo search's.
  StereoInput in;
  RectifiedGeometry g;
  ASSERT_TRUE(aloe_pair(in, g));
  Detector det(DetectorConfig{}, g);
  const FrameResult first = det.process(in);
  const auto with_depth = [](const FrameResult& r) {
    return static_cast<int>(std::count_if(r.edges.begin(), r.edges.end(), [](const DetectedEdge& e) { return e.rho > 0; }));
  };
  EXPECT_EQ(first.stereo_new.total(), static_cast<int>(first.edges.size()));
  EXPECT_EQ(first.stereo_propagated.total(), 0);
  EXPECT_EQ(first.stereo_new.measured, with_depth(first));
  // A real pair's row holds many alike edges: every way of losing a depth occurs.
  EXPECT_GT(first.stereo_new.no_candidate, 0);
  EXPECT_GT(first.stereo_new.ambiguous, 0);
  EXPECT_GT(first.stereo_new.over_listed, 0);

  in.t += 50'000'000;
  const FrameResult second = det.process(in);
  EXPECT_EQ(second.stereo_new.total() + second.stereo_propagated.total(), static_cast<int>(second.edges.size()));
  EXPECT_GT(second.stereo_propagated.measured, first.stereo_new.measured / 2) << "the depths found again in their intervals";
}

// The search's work is bounded by the image, never by a calibration value: a
// baseline of 6,000 km (the rig's bound raised) must not hang the search.
// The row is the limit, and the pair is searched like any other.
TEST(Detector, AnAbsurdBaselineSearchesNoMoreThanTheRow) {
  StereoInput in;
  RectifiedGeometry g;
  ASSERT_TRUE(aloe_pair(in, g));
  g.baseline = 6e6;
  DetectorConfig c;
  c.max_baseline_m = 1e7;
  Detector det(c, g);
  const FrameResult r = det.process(in);
  EXPECT_EQ(r.stereo_new.total(), static_cast<int>(r.edges.size()));
  EXPECT_GT(r.stereo_new.measured, 0);
}

TEST(Detector, RefusesWhatItCannotDo) {
  RectifiedGeometry mono;
  mono.width = 64, mono.height = 48, mono.fx = mono.fy = 50, mono.cx = 31.5, mono.cy = 23.5;
  EXPECT_THROW(Detector(DetectorConfig{}, mono), std::invalid_argument) << "stereo mode without a baseline";
}

TEST(Detector, ARobotStandingStillSeesNoPhantom) {
  // The photographed corridor, the robot standing still for 3 s. The same scene frame after frame: a
  // wrong stereo match of an edge that flickers between neighbouring pixels
  // is not refuted by any motion, and repeated it becomes certain. Before a
  // still camera's edges kept the depths of the old ones beside them, this
  // run raised the vision alarm in 5 frames of the stop.
  synth::SynthOptions o = photo_corridor(320, 240, {{synth::MotionEvent::Kind::stop, 1.0, 4.0, 0, 0.5}});
  o.imaging.gamma = 2.2, o.imaging.vignetting = 0.3;
  const Sequence seq = Sequence::open(test::generated(o, "corridor_photos_stop_320x240_211"));
  const fs::path out = test::scratch("det_still");
  cli::run_detector(seq, out, {});
  const auto frames = csv::read_result_frames(out / "frames.csv", stderr_reporter());
  ASSERT_GT(frames.size(), 90u);
  int vision = 0;
  for (const ResultFrame& f : frames) vision += f.vision_alarm;
  EXPECT_EQ(vision, 0) << "nothing is in the volume in this corridor";
}

TEST(Detector, MonoSeesNoPhantomWhileTheRobotTurnsOnTheSpotAndBacksUp) {
  // The photographed corridor; the robot turns 35 degrees on the spot, then backs up. Mono's depths come from the temporal search alone:
  // with its candidates' mean as the measurement where they lay at several
  // places (mono.temporal_max_listed: 0), this run raised the vision alarm in
  // 3 frames of the turn with nothing in the volume.
  const synth::SynthOptions o = photo_corridor(
      640, 480, {{synth::MotionEvent::Kind::turn, 1.0, 3.0, 35, 0.5}, {synth::MotionEvent::Kind::reverse, 4.5, 2.0, 0, 0.5}});
  const Sequence seq = Sequence::open(test::generated(o, "corridor_photos_turn_reverse_640x480_211"));
  const fs::path out = test::scratch("det_mono_turn_reverse");
  cli::RunOptions mono;
  mono.config.mode = Mode::mono;
  cli::run_detector(seq, out, mono);
  const auto frames = csv::read_result_frames(out / "frames.csv", stderr_reporter());
  ASSERT_EQ(frames.size(), seq.gt_frames().size());
  int empty = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (seq.gt_frames()[i].anything_in_volume) continue;  // the walls at the turn and the corridor's end
    ++empty;
    EXPECT_FALSE(frames[i].vision_alarm) << "frame " << i << ": " << frames[i].n_obstacle_edges << " obstacle edges";
  }
  EXPECT_GT(empty, 100);
}

TEST(Detector, AnObstacleStaysAlarmedWhileTheRobotStandsBeforeIt) {
  // A cable 12 cm above the camera; the robot stops 0.5-0.7 m before it and stands for 1.5 s.
  synth::SynthOptions o = dark_cable(5, 0.4, 6);
  o.frames = 130;
  o.variant.height_offset_m = 0.12;
  o.variant.events = {{synth::MotionEvent::Kind::stop, 4.5, 10.0, 0, 0.5}};
  const Sequence seq = Sequence::open(test::generated(o, "cable_stand_320x240_5"));
  const fs::path out = test::scratch("det_stand");
  cli::run_detector(seq, out, {});
  const auto frames = csv::read_result_frames(out / "frames.csv", stderr_reporter());
  ASSERT_EQ(frames.size(), seq.gt_frames().size());
  int standing = 0, alarmed = 0;
  for (std::size_t i = 100; i < frames.size(); ++i) {  // from 5 s on the robot stands
    ASSERT_TRUE(seq.gt_frames()[i].obstacle_in_volume) << "frame " << i;
    ++standing;
    alarmed += frames[i].alarm;
  }
  EXPECT_EQ(alarmed, standing) << "every standing frame keeps the alarm";
}

// A black, a saturated, a grey and a frozen frame in the middle of a run: each
// is flagged in frames.csv (vision_ok 0), counted in summary.json by its
// cause and said on the command line, and the run goes on. The frozen frame
// (the last image again while the odometry moved) is not used, so the motion
// carries on from the odometry.
TEST(Detector, BlindFramesAreFlaggedAndAFrozenOneIsNotUsed) {
  const fs::path good = test::generated("cable", 24);
  const fs::path dir = test::copy_of(good, "det_blind_frames");
  const Sequence probe = Sequence::open(dir);
  const auto image = [&](int cam, std::size_t i) {
    return dir / "mav0" / ("cam" + std::to_string(cam)) / "data" / (std::to_string(probe.timestamp(i)) + ".png");
  };
  const cv::Size size(probe.geometry().width, probe.geometry().height);
  for (int cam : {0, 1}) {
    cv::imwrite(image(cam, 6).string(), cv::Mat1b(size, uchar(3)));
    cv::imwrite(image(cam, 9).string(), cv::Mat1b(size, uchar(255)));
    cv::imwrite(image(cam, 12).string(), cv::Mat1b(size, uchar(128)));
    fs::copy_file(image(cam, 14), image(cam, 15), fs::copy_options::overwrite_existing);
  }
  const Sequence seq = Sequence::open(dir);
  std::vector<std::string> said;
  cli::RunOptions o;
  o.report = [&](Severity, const std::string& m) { said.push_back(m); };
  const fs::path out = test::scratch("det_blind_frames_out");
  cli::run_detector(seq, out, o);
  const auto frames = csv::read_result_frames(out / "frames.csv", stderr_reporter());
  ASSERT_EQ(frames.size(), seq.frame_count());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const bool blind = i == 6 || i == 9 || i == 12 || i == 15;
    EXPECT_EQ(frames[i].vision_ok, !blind) << "frame " << i;
  }
  EXPECT_EQ(frames[15].n_edges, 0) << "a frozen frame is not used";
  std::ifstream in(out / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["blind_frames"], (nlohmann::json{{"dark", 1}, {"saturated", 1}, {"few_edges", 1}, {"frozen", 1}}));
  EXPECT_EQ(summary["tracking_unreliable_frames"].get<int>(), 0);
  ASSERT_EQ(said.size(), 8u);
  EXPECT_NE(said[0].find("frame 6 (" + std::to_string(seq.timestamp(6)) + "): vision blind (dark)"), std::string::npos) << said[0];
  EXPECT_NE(said[1].find("frame 7"), std::string::npos) << said[1];
  EXPECT_NE(said[1].find("vision back"), std::string::npos) << said[1];
  EXPECT_NE(said[2].find("(saturated)"), std::string::npos) << said[2];
  EXPECT_NE(said[4].find("(few_edges)"), std::string::npos) << said[4];
  EXPECT_NE(said[6].find("frame 15"), std::string::npos) << said[6];
  EXPECT_NE(said[6].find("(frozen)"), std::string::npos) << said[6];
  // The motion over the frozen frame is the odometry's: the chained poses
  // stay as near the truth as the untouched run's.
  const fs::path ref_out = test::scratch("det_blind_frames_ref");
  cli::run_detector(Sequence::open(good), ref_out, {});
  std::ifstream ref_in(ref_out / "summary.json");
  const auto ref = nlohmann::json::parse(ref_in);
  EXPECT_LT(summary["motion"]["end_drift_share"].get<double>(), ref["motion"]["end_drift_share"].get<double>() + 0.02)
      << "untouched: " << ref["motion"]["end_drift_share"];
}

// Odometry that claims three times the motion the images show (slipping
// wheels, a wrong wheel radius): the tracked steps disagree with it by more
// than a quarter of its length and are flagged. They stay the motion: pulled
// by the prior they drift, but the odometry alone would drift twice as far.
TEST(Detector, TrackingThatTheOdometryContradictsIsMarkedUnreliable) {
  const fs::path dir = test::copy_of(test::generated("cable", 24), "det_odometry_slips");
  const fs::path odom = dir / "mav0" / "odom0" / "data.csv";
  std::vector<csv::Row> rows = csv::read(odom);
  std::ofstream out(odom);
  out << "#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w,q_x,q_y,q_z\n";
  for (const csv::Row& r : rows) {
    out << r.fields[0];
    for (int c = 1; c < 8; ++c) out << "," << (c <= 3 ? std::to_string(3 * std::stod(r.fields[c])) : r.fields[c]);
    out << "\n";
  }
  out.close();
  const fs::path run = test::scratch("det_odometry_slips_out");
  cli::run_detector(Sequence::open(dir), run, {});
  std::ifstream in(run / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  EXPECT_GT(summary["tracking_unreliable_frames"].get<int>(), 15) << summary["tracking_unreliable_frames"];
  EXPECT_LT(summary["motion"]["end_drift_share"].get<double>(), 0.6 * summary["motion"]["prior_end_drift_share"].get<double>());
  // The untouched sequence has none.
  const fs::path ref = test::scratch("det_odometry_true_out");
  cli::run_detector(Sequence::open(test::generated("cable", 24)), ref, {});
  std::ifstream ref_in(ref / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(ref_in)["tracking_unreliable_frames"].get<int>(), 0);
}
