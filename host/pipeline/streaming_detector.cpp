#include "host/pipeline/streaming_detector.hpp"

namespace thinobs {

StreamingDetector::StreamingDetector(const DetectorConfig& config, const RectifiedGeometry& geometry,
                                     const std::optional<SonarRing>& sonar_ring, const Eigen::Isometry3d& imu_T_BS,
                                     const Reporter& report)
    : detector_(config, geometry, sonar_ring, report), priors_(geometry.T_B_C, imu_T_BS, config.stream, report) {}

void StreamingDetector::process(Timestamp t, const cv::Mat1b& left, const cv::Mat1b& right, FrameResult& out) {
  input_.t = t;
  input_.left = left;
  input_.right = right;
  input_.prior.reset();
  if (previous_) input_.prior = priors_.between(*previous_, t);
  input_.sonar.clear();
  // Readings up to the frame's time, in the order they came; later ones wait.
  for (auto it = sonar_.begin(); it != sonar_.end();) {
    if (it->t <= t) {
      input_.sonar.push_back(*it);
      it = sonar_.erase(it);
    } else {
      ++it;
    }
  }
  detector_.process(input_, out);
  if (out.used()) previous_ = t;  // a frozen frame's motion goes into the next frame's prior
}

}  // namespace thinobs
