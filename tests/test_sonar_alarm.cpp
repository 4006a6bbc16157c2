#include <gtest/gtest.h>

#include "host/pipeline/sonar_alarm.hpp"
#include "tools/synth/render.hpp"
#include "tools/synth/scenes.hpp"
#include "tools/synth/sensors.hpp"

using namespace thinobs;

namespace {
const Volume kVolume{-0.3, 0.3, -0.45, 0.27, 0.25, 1.5};
Eigen::Isometry3d camera_from_body() { return synth::CameraRig::ground_robot(640, 480).T_body_left.inverse(); }
SonarReading reading(Timestamp t, double front, double others = kNaN) {
  SonarReading r{t, std::vector<double>(9, others)};
  r.range_m[0] = front;
  return r;
}
}  // namespace

TEST(SonarAlarm, FiresOnlyWhenTheMeanOfFiveReadingsLandsInTheFootprint) {
  SonarAlarm a(synth::default_sonar_ring(), kVolume, camera_from_body());
  // The front sonar sits 0.17 m ahead of the body origin; the camera 0.10 m ahead.
  // A range r puts the echo at camera z = 0.07 + r: inside [0.25, 1.5] for r in [0.18, 1.43].
  for (int i = 0; i < 4; ++i) a.add(reading(i, 1.0));
  EXPECT_FALSE(a.alarm()) << "fewer than 5 readings";
  a.add(reading(4, 1.0));
  EXPECT_TRUE(a.alarm());
  const Eigen::Vector3d echo = a.echo_in_camera(0, 1.0);
  EXPECT_NEAR(echo.z(), 1.07, 1e-9);
  EXPECT_NEAR(echo.x(), 0.06, 1e-9);  // the ring's centre is 6 cm right of the left camera
  // One far reading moves the mean out: (4 * 1.0 + 3.0) / 5 = 1.4 -> z = 1.47, still in; two move it out.
  a.add(reading(5, 3.0));
  EXPECT_TRUE(a.alarm());
  a.add(reading(6, 3.0));
  EXPECT_FALSE(a.alarm());
}

TEST(SonarAlarm, NoEchoCountsAsMaxRangeAndSideSonarsSeeWallsOutsideS) {
  SonarAlarm a(synth::default_sonar_ring(), kVolume, camera_from_body());
  for (int i = 0; i < 5; ++i) a.add(reading(i, kNaN));
  EXPECT_FALSE(a.alarm());
  // A corridor wall 1 m to the side: the 40-degree sonars see it at 1/sin(40) m, outside the footprint.
  SonarAlarm b(synth::default_sonar_ring(), kVolume, camera_from_body());
  for (int i = 0; i < 5; ++i) {
    SonarReading r{i, std::vector<double>(9, kNaN)};
    r.range_m[1] = r.range_m[8] = (1.0 - 0.17 * std::sin(40 * M_PI / 180)) / std::sin(40 * M_PI / 180);
    b.add(r);
  }
  EXPECT_FALSE(b.alarm());
}

TEST(SonarAlarm, AdvanceToFeedsReadingsUpToTheFrameTime) {
  SonarAlarm a(synth::default_sonar_ring(), kVolume, camera_from_body());
  std::vector<SonarReading> rs;
  for (int i = 0; i < 10; ++i) rs.push_back(reading(100 * i, i < 5 ? 3.0 : 0.8));
  a.advance_to(450, rs);
  EXPECT_FALSE(a.alarm());
  a.advance_to(850, rs);  // the last five: 3.0 and four of 0.8, mean 1.24, echo at z = 1.31
  EXPECT_TRUE(a.alarm());
}
