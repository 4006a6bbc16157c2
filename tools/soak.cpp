// thinobs_soak SEQ [FRAMES]: the detector over a sequence's frames back and
// forth (1, 2, ..., n, n-1, ...) for FRAMES frames (10,000 by default), one
// FrameResult reused as a robot's loop would, writing nothing. It prints the
// resident memory every thousand frames and, at the end, the peak and the
// growth since frame 1,000: a long run must stay flat (tools/scripts/soak.sh).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "host/io/sequence.hpp"
#include "host/pipeline/detector.hpp"
#include "tools/console.hpp"

namespace {

// kB of a /proc/self/status field (VmRSS: now, VmHWM: the peak).
long status_kb(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field + ":", 0) == 0) return std::atol(line.c_str() + field.size() + 1);
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: thinobs_soak SEQ [FRAMES]\n");
    return 2;
  }
  try {
    const thinobs::Sequence seq = thinobs::Sequence::open(argv[1], thinobs::stderr_reporter());
    const long frames = argc > 2 ? std::atol(argv[2]) : 10000;
    const long n = static_cast<long>(seq.frame_count());
    if (n < 2 || frames < 1) throw std::invalid_argument("needs a sequence of 2 frames or more and FRAMES > 0");
    thinobs::DetectorConfig config;
    if (!seq.stereo()) config.mode = thinobs::Mode::mono;
    if (seq.volume()) config.volume = *seq.volume();
    thinobs::Detector detector(config, seq.geometry(), seq.sonar_ring(), thinobs::stderr_reporter());
    thinobs::FrameResult r;
    long rss_at_1000 = 0, alarms = 0;
    for (long k = 0; k < frames; ++k) {
      const long phase = k % (2 * (n - 1));
      const auto frame = seq.load(static_cast<std::size_t>(phase < n ? phase : 2 * (n - 1) - phase));
      if (!frame) continue;
      thinobs::StereoInput in;
      in.t = 1'000'000'000LL + k * 50'000'000LL;  // 20 Hz, always forward in time
      in.left = frame->left;
      if (seq.stereo()) in.right = frame->right;
      detector.process(in, r);  // no prior: constant velocity, turned at each end
      alarms += r.alarm;
      if (k + 1 == 1000) rss_at_1000 = status_kb("VmRSS");
      if ((k + 1) % 1000 == 0)
        std::fprintf(stderr, "frame %ld: resident %.1f MB (peak %.1f MB)\n", k + 1, status_kb("VmRSS") / 1024.0,
                     status_kb("VmHWM") / 1024.0);
    }
    const long end = status_kb("VmRSS");
    std::printf("frames %ld, alarm frames %ld, peak resident %.1f MB, resident at the end %.1f MB", frames, alarms,
                status_kb("VmHWM") / 1024.0, end / 1024.0);
    if (rss_at_1000 > 0) std::printf(", growth since frame 1000 %+.1f MB", (end - rss_at_1000) / 1024.0);
    std::printf("\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "thinobs_soak: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
