// thinobs_minimal SEQ: the detector over a sequence (DATA.md), as a robot's
// program would run it, printing "timestamp,alarm" per frame and nothing else
// on stdout. Default configuration, with the sequence's volume when it has
// one, as `thinobs run` does.
#include <iostream>

#include "host/estimation/motion_prior.hpp"
#include "host/io/sequence.hpp"
#include "host/pipeline/detector.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: thinobs_minimal SEQ\n";
    return 2;
  }
  try {
    const thinobs::Reporter to_stderr([](thinobs::Severity, const std::string& m) { std::cerr << m << "\n"; });
    const thinobs::Sequence seq = thinobs::Sequence::open(argv[1], to_stderr);
    thinobs::DetectorConfig config;
    if (seq.volume()) config.volume = *seq.volume();
    const thinobs::RectifiedGeometry& g = seq.geometry();
    thinobs::Detector detector(config, g, seq.sonar_ring(), to_stderr);
    const thinobs::MotionPriorSource priors(g.T_B_C, seq.odometry(), seq.imu(),
                                            seq.imu_sensor() ? seq.imu_sensor()->T_BS : Eigen::Isometry3d::Identity());
    thinobs::FrameResult result;
    std::optional<thinobs::Timestamp> previous;  // the last frame the detector used
    std::size_t next_sonar = 0;
    for (std::size_t i = 0; i < seq.frame_count(); ++i) {
      const auto frame = seq.load(i);
      if (!frame) continue;  // reported, skipped
      thinobs::StereoInput in;
      in.t = frame->t;
      in.left = frame->left;
      in.right = frame->right;
      if (previous) in.prior = priors.between(*previous, frame->t);
      while (next_sonar < seq.sonar().size() && seq.sonar()[next_sonar].t <= frame->t)
        in.sonar.push_back(seq.sonar()[next_sonar++]);
      detector.process(in, result);
      if (result.used()) previous = frame->t;
      std::cout << result.t << "," << result.alarm << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "thinobs_minimal: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
