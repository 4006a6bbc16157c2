// thinobs_minimal SEQ: the detector over a sequence (DATA.md), as a robot's
// program would run it, printing "timestamp,alarm" per frame and nothing else
// on stdout. Default configuration, with the sequence's volume when it has
// one, as `thinobs run` does.
#include <iostream>

#include "host/io/sequence.hpp"
#include "host/pipeline/sequence_feed.hpp"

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
    // The streaming API a robot feeds from its drivers; here the sequence's
    // logs are played into it (SequenceFeed), as `thinobs run` does.
    thinobs::StreamingDetector detector = thinobs::streaming_detector_for(seq, config, to_stderr);
    thinobs::SequenceFeed feed(seq);
    thinobs::FrameResult result;
    for (std::size_t i = 0; i < seq.frame_count(); ++i) {
      const auto frame = seq.load(i);
      if (!frame) continue;  // reported, skipped
      feed.feed_until(frame->t, detector);
      detector.process(frame->t, frame->left, frame->right, result);
      std::cout << result.t << "," << result.alarm << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "thinobs_minimal: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
