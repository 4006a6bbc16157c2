// The streaming API: samples pushed as they arrive, late ones within the
// window put in their place, later ones and gaps reported, memory bounded,
// and the folder reader (SequenceFeed) as one of its users.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "fixtures.hpp"
#include "host/pipeline/sequence_feed.hpp"

using namespace thinobs;

namespace {

struct Said {
  std::vector<std::string> lines;
  Reporter reporter() {
    return [this](Severity, const std::string& m) { lines.push_back(m); };
  }
  bool has(const std::string& part) const {
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(part) != std::string::npos; });
  }
};

ImuSample imu_at(Timestamp t) {
  ImuSample s;
  s.t = t;
  s.gyro = Eigen::Vector3d(0.1, -0.2, 0.3);
  s.accel = Eigen::Vector3d(0, 0, 9.81);
  return s;
}

constexpr Timestamp kMs = 1'000'000;

bool same_motion(const MotionPrior& a, const MotionPrior& b) {
  return a.source == b.source && a.gyro == b.gyro && a.T_new_current.matrix() == b.T_new_current.matrix() &&
         a.up_current.has_value() == b.up_current.has_value() && (!a.up_current || *a.up_current == *b.up_current);
}

void expect_same_frames(const FrameResult& a, const FrameResult& b, std::size_t i) {
  ASSERT_EQ(a.edges.size(), b.edges.size()) << "frame " << i;
  EXPECT_EQ(a.alarm, b.alarm) << "frame " << i;
  EXPECT_EQ(a.obstacle_edges, b.obstacle_edges) << "frame " << i;
  for (std::size_t k = 0; k < a.edges.size(); ++k)
    if (a.edges[k].rho != b.edges[k].rho || a.edges[k].sigma != b.edges[k].sigma) {
      ADD_FAILURE() << "frame " << i << " edge " << k << ": rho " << a.edges[k].rho << " vs " << b.edges[k].rho;
      return;
    }
}

}  // namespace

TEST(Streaming, SamplesLateWithinTheWindowArePutInPlaceAndSaidSo) {
  Said said;
  MotionPriorSource in_order(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  MotionPriorSource shuffled(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), StreamParams{}, said.reporter());
  std::vector<ImuSample> samples;
  for (Timestamp t = 0; t <= 200 * kMs; t += 5 * kMs) samples.push_back(imu_at(t));
  for (const ImuSample& s : samples) in_order.add_imu(s);
  // Pairs swapped: each second sample comes 5 ms late.
  for (std::size_t i = 0; i + 1 < samples.size(); i += 2) {
    EXPECT_TRUE(shuffled.add_imu(samples[i + 1]));
    EXPECT_TRUE(shuffled.add_imu(samples[i]));
  }
  shuffled.add_imu(samples.back());
  EXPECT_EQ(shuffled.imu_counts().reordered, static_cast<int>(samples.size() / 2));
  EXPECT_EQ(shuffled.imu_counts().dropped, 0);
  EXPECT_TRUE(said.has("imu0 sample at 0: 0.005 s late, put in its place")) << said.lines.front();
  EXPECT_TRUE(same_motion(in_order.between(20 * kMs, 170 * kMs), shuffled.between(20 * kMs, 170 * kMs)));
  EXPECT_EQ(in_order.between(20 * kMs, 170 * kMs).source, MotionPrior::Source::gyro);
}

TEST(Streaming, SamplesLaterThanTheWindowAndRepeatedTimesAreDroppedAndNamed) {
  Said said;
  StreamParams p;
  p.late_window_s = 0.05;
  MotionPriorSource src(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), p, said.reporter());
  for (Timestamp t = 100 * kMs; t <= 300 * kMs; t += 5 * kMs) src.add_imu(imu_at(t));
  EXPECT_FALSE(src.add_imu(imu_at(240 * kMs + 1)));  // 60 ms behind the newest
  EXPECT_TRUE(said.has("imu0 sample at 240000001: dropped, 0.060 s late (the window is 0.050 s)"));
  EXPECT_FALSE(src.add_imu(imu_at(295 * kMs)));
  EXPECT_TRUE(said.has("imu0 sample at 295000000: dropped, a sample of that time is already held"));
  EXPECT_EQ(src.imu_counts().dropped, 2);
  PoseSample late;
  late.t = 10 * kMs;
  src.add_odometry(PoseSample{400 * kMs, Eigen::Isometry3d::Identity()});
  EXPECT_FALSE(src.add_odometry(late));
  EXPECT_TRUE(said.has("odom0 sample at 10000000: dropped"));
}

TEST(Streaming, AGapIsReportedAndNoPriorSpansIt) {
  Said said;
  MotionPriorSource src(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), StreamParams{}, said.reporter());
  for (Timestamp t = 0; t <= 100 * kMs; t += 5 * kMs) src.add_imu(imu_at(t));
  for (Timestamp t = 400 * kMs; t <= 600 * kMs; t += 5 * kMs) src.add_imu(imu_at(t));  // 0.3 s lost
  EXPECT_EQ(src.imu_counts().gaps, 1);
  EXPECT_TRUE(said.has("imu0: no sample for 0.300 s (100000000 to 400000000): no prior spans the gap"));
  EXPECT_EQ(src.between(50 * kMs, 450 * kMs).source, MotionPrior::Source::constant_velocity) << "across the gap";
  EXPECT_EQ(src.between(450 * kMs, 500 * kMs).source, MotionPrior::Source::gyro) << "after it";
  EXPECT_EQ(src.between(20 * kMs, 70 * kMs).source, MotionPrior::Source::gyro) << "before it";
}

TEST(Streaming, APriorBeyondTheNewestSampleIsIncompleteUntilOneArrives) {
  MotionPriorSource src(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity());
  for (Timestamp t = 0; t <= 100 * kMs; t += 5 * kMs) src.add_imu(imu_at(t));
  EXPECT_FALSE(src.covers(102 * kMs));
  EXPECT_EQ(src.between(50 * kMs, 102 * kMs).source, MotionPrior::Source::constant_velocity);
  src.add_imu(imu_at(105 * kMs));
  EXPECT_TRUE(src.covers(102 * kMs));
  EXPECT_EQ(src.between(50 * kMs, 102 * kMs).source, MotionPrior::Source::gyro);
}

TEST(Streaming, MemoryIsBoundedByTheHistory) {
  StreamParams p;
  p.history_s = 2;
  MotionPriorSource src(Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), p);
  std::size_t most = 0;
  for (Timestamp t = 0; t <= 60'000 * kMs; t += 5 * kMs) {  // a minute at 200 Hz
    src.add_imu(imu_at(t));
    most = std::max(most, src.samples_held());
  }
  EXPECT_LE(most, static_cast<std::size_t>(3 * 200 + 1)) << "history and half of it again at most";
  EXPECT_EQ(src.between(59'900 * kMs, 59'950 * kMs).source, MotionPrior::Source::gyro);
  EXPECT_EQ(src.between(10'000 * kMs, 10'050 * kMs).source, MotionPrior::Source::constant_velocity) << "forgotten";
}

TEST(Streaming, SonarReadingsWaitForTheFrameOfTheirTime) {
  const Sequence seq = Sequence::open(test::generated("cable", 6));
  ASSERT_TRUE(seq.sonar_ring());
  StreamingDetector det = streaming_detector_for(seq, DetectorConfig{});
  SonarReading ahead;
  ahead.t = seq.timestamp(3);
  ahead.range_m.assign(seq.sonar_ring()->count(), 0.3);
  det.add_sonar(ahead);
  FrameResult r;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto f = seq.load(i);
    det.process(f->t, f->left, f->right, r);
    EXPECT_EQ(det.sonar_waiting(), 1u) << "frame " << i;
  }
  const auto f = seq.load(3);
  det.process(f->t, f->left, f->right, r);
  EXPECT_EQ(det.sonar_waiting(), 0u);
}

// The logs pushed as a robot's drivers would: IMU and odometry interleaved,
// each burst of samples shuffled within 20 ms, frames when their samples
// are in. The results equal the folder reader's, edge for edge.
TEST(Streaming, ShuffledSamplesWithinTheWindowGiveTheFolderReadersResults) {
  const Sequence seq = Sequence::open(test::generated("cable", 20));
  DetectorConfig config;
  if (seq.volume()) config.volume = *seq.volume();
  StreamingDetector reader = streaming_detector_for(seq, config), robot = streaming_detector_for(seq, config);
  SequenceFeed feed(seq);
  std::mt19937 random(7);
  std::size_t imu = 0, odometry = 0, sonar = 0;
  FrameResult a, b;
  for (std::size_t i = 0; i < seq.frame_count(); ++i) {
    const auto frame = seq.load(i);
    feed.feed_until(frame->t, reader);
    reader.process(frame->t, frame->left, frame->right, a);
    // Every sample up to 10 ms past the frame, in bursts of 4 shuffled.
    std::vector<std::function<void()>> burst;
    const auto flush = [&] {
      std::shuffle(burst.begin(), burst.end(), random);
      for (auto& push : burst) push();
      burst.clear();
    };
    const Timestamp until = frame->t + 10 * kMs;
    while (imu < seq.imu().size() && seq.imu()[imu].t <= until) {
      burst.push_back([&, s = seq.imu()[imu++]] { robot.add_imu(s); });
      if (odometry < seq.odometry().size() && seq.odometry()[odometry].t <= until)
        burst.push_back([&, s = seq.odometry()[odometry++]] { robot.add_odometry(s); });
      if (burst.size() >= 4) flush();
    }
    while (odometry < seq.odometry().size() && seq.odometry()[odometry].t <= until) robot.add_odometry(seq.odometry()[odometry++]);
    flush();
    while (sonar < seq.sonar().size() && seq.sonar()[sonar].t <= frame->t) robot.add_sonar(seq.sonar()[sonar++]);
    ASSERT_TRUE(robot.ready(frame->t) || i + 1 == seq.frame_count()) << "frame " << i;
    robot.process(frame->t, frame->left, frame->right, b);
    expect_same_frames(a, b, i);
  }
  EXPECT_GT(robot.priors().imu_counts().reordered, 10);
  EXPECT_EQ(robot.priors().imu_counts().dropped, 0);
}
