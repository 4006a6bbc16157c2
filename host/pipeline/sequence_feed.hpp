#pragma once
// A sequence folder played into a StreamingDetector: before each frame, every
// IMU and odometry sample up to the first at or after the frame's time (what
// a robot has once its streams cover the frame) and every sonar reading up to
// it. The folder reader is one user of the streaming API, and gives the same
// results as a robot that waited for its samples.
#include "host/io/sequence.hpp"
#include "host/pipeline/streaming_detector.hpp"

namespace thinobs {

class SequenceFeed {
 public:
  explicit SequenceFeed(const Sequence& sequence) : sequence_(sequence) {}
  void feed_until(Timestamp t, StreamingDetector& detector);

 private:
  const Sequence& sequence_;
  std::size_t imu_ = 0, odometry_ = 0, sonar_ = 0;  // the next sample of each stream
};

// A Detector with the sequence's sonar ring and IMU mounting.
StreamingDetector streaming_detector_for(const Sequence& sequence, const DetectorConfig& config, const Reporter& report = {});

}  // namespace thinobs
