#include "host/pipeline/sonar_alarm.hpp"

#include <cmath>
#include <numeric>

namespace thinobs {

SonarAlarm::SonarAlarm(const SonarRing& ring, const Volume& volume, const Eigen::Isometry3d& T_C_B)
    : ring_(ring), volume_(volume), T_C_B_(T_C_B), last_(ring.count()) {}

void SonarAlarm::advance_to(Timestamp t, const std::vector<SonarReading>& readings) {
  while (next_ < readings.size() && readings[next_].t <= t) add(readings[next_++]);
}

void SonarAlarm::add(const SonarReading& reading) {
  for (int i = 0; i < ring_.count() && i < static_cast<int>(reading.range_m.size()); ++i) {
    const double r = reading.range_m[i];
    // No echo means nothing within range: it counts as max_range and keeps the mean high.
    last_[i].push_back(std::isfinite(r) ? std::min(r, ring_.max_range) : ring_.max_range);
    if (static_cast<int>(last_[i].size()) > kWindow) last_[i].pop_front();
  }
}

Eigen::Vector3d SonarAlarm::echo_in_camera(int sonar, double range) const {
  const double yaw = ring_.yaw_deg[sonar] * M_PI / 180.0;
  const Eigen::Vector3d dir(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d origin = Eigen::Vector3d(0, 0, ring_.height) + ring_.ring_radius * dir;
  return T_C_B_ * (origin + range * dir);
}

bool SonarAlarm::in_footprint(const Eigen::Vector3d& p) const {
  return p.x() >= volume_.x_min && p.x() <= volume_.x_max && p.z() >= volume_.z_min && p.z() <= volume_.z_max;
}

bool SonarAlarm::alarm() const {
  for (int i = 0; i < ring_.count(); ++i) {
    if (static_cast<int>(last_[i].size()) < kWindow) continue;
    const double mean = std::accumulate(last_[i].begin(), last_[i].end(), 0.0) / kWindow;
    if (mean < ring_.max_range && in_footprint(echo_in_camera(i, mean))) return true;
  }
  return false;
}

}  // namespace thinobs
