#pragma once
// The sonar rule of the paper's system (Section 4), in one place for every
// method: a sonar fires when the mean of its last 5 readings, taken along its
// beam from its place on the ring, lands inside the footprint of the volume S.
#include <deque>
#include <vector>

#include "host/types.hpp"

namespace thinobs {

class SonarAlarm {
 public:
  static constexpr int kWindow = 5;

  // T_C_B: rectified left camera <- body, where S is defined.
  SonarAlarm(const SonarRing& ring, const Volume& volume, const Eigen::Isometry3d& T_C_B);

  // Feeds every reading up to and including time t (readings must be in time order).
  void advance_to(Timestamp t, const std::vector<SonarReading>& readings);
  void add(const SonarReading& reading);

  bool alarm() const;
  // The echo of sonar i at `range` metres along its beam, in the camera frame.
  Eigen::Vector3d echo_in_camera(int sonar, double range) const;
  // The footprint of S: its extent across (x) and ahead (z); height is left
  // out because the sonars look along their own plane.
  bool in_footprint(const Eigen::Vector3d& p_camera) const;

 private:
  SonarRing ring_;
  Volume volume_;
  Eigen::Isometry3d T_C_B_;
  std::vector<std::deque<double>> last_;  // per sonar, the last kWindow ranges (no echo = max_range)
  std::size_t next_ = 0;                  // next unread reading for advance_to
};

}  // namespace thinobs
