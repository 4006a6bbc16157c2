#include "host/pipeline/sequence_feed.hpp"

namespace thinobs {

void SequenceFeed::feed_until(Timestamp t, StreamingDetector& detector) {
  const auto& imu = sequence_.imu();
  const auto& odometry = sequence_.odometry();
  const auto& sonar = sequence_.sonar();
  while (imu_ < imu.size() && (imu_ == 0 || imu[imu_ - 1].t < t)) detector.add_imu(imu[imu_++]);
  while (odometry_ < odometry.size() && (odometry_ == 0 || odometry[odometry_ - 1].t < t))
    detector.add_odometry(odometry[odometry_++]);
  while (sonar_ < sonar.size() && sonar[sonar_].t <= t) detector.add_sonar(sonar[sonar_++]);
}

StreamingDetector streaming_detector_for(const Sequence& sequence, const DetectorConfig& config, const Reporter& report) {
  return StreamingDetector(config, sequence.geometry(), sequence.sonar_ring(),
                           sequence.imu_sensor() ? sequence.imu_sensor()->T_BS : Eigen::Isometry3d::Identity(), report);
}

}  // namespace thinobs
