#pragma once
// The detector fed as a robot's sensors deliver: frames, IMU samples,
// odometry and sonar readings pushed one by one with their timestamps. A
// frame's prior comes from what has arrived by then (MotionPriorSource, its
// memory bounded by stream.history_s); sonar readings up to the frame's time
// go with it, in the order they came. No file I/O, no threads.
//
//   StreamingDetector det(config, geometry, sonar_ring, imu_T_BS, report);
//   det.add_imu(sample); det.add_odometry(pose); det.add_sonar(reading);  // as they come
//   det.process(t, left, right, result);                                  // per frame
//
// A frame is best processed once each stream has a sample at or after its
// time (ready()): the prior then spans the whole step.
#include <deque>
#include <optional>

#include "host/estimation/motion_prior.hpp"
#include "host/pipeline/detector.hpp"

namespace thinobs {

class StreamingDetector {
 public:
  // imu_T_BS: body <- IMU sensor (identity without an IMU).
  StreamingDetector(const DetectorConfig& config, const RectifiedGeometry& geometry,
                    const std::optional<SonarRing>& sonar_ring = std::nullopt,
                    const Eigen::Isometry3d& imu_T_BS = Eigen::Isometry3d::Identity(), const Reporter& report = {});

  bool add_imu(const ImuSample& sample) { return priors_.add_imu(sample); }
  bool add_odometry(const PoseSample& sample) { return priors_.add_odometry(sample); }
  void add_sonar(const SonarReading& reading) { sonar_.push_back(reading); }
  bool ready(Timestamp t) const { return priors_.covers(t); }

  // right: empty in mono mode. `out`'s buffers are reused (Detector::process).
  void process(Timestamp t, const cv::Mat1b& left, const cv::Mat1b& right, FrameResult& out);
  // The prior the last frame was given (nullopt for the first frame).
  const std::optional<MotionPrior>& last_prior() const { return input_.prior; }

  const Detector& detector() const { return detector_; }
  const MotionPriorSource& priors() const { return priors_; }
  std::size_t sonar_waiting() const { return sonar_.size(); }

 private:
  Detector detector_;
  MotionPriorSource priors_;
  std::deque<SonarReading> sonar_;
  std::optional<Timestamp> previous_;  // the last frame used: the next prior runs from it
  StereoInput input_;
};

}  // namespace thinobs
