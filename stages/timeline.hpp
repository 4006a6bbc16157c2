#pragma once
// Where a frame's time goes, for profiling: spans on the host's steady clock
// of the detector's host steps and, from an OpenCL queue made with profiling
// on, of its commands' device times, moved onto that clock. Off until
// started (one check a step when off); thread-safe. bench/'s opencl_profiled
// run records one and writes it as a trace (docs/OPENCL.md).
#include <chrono>
#include <string>
#include <vector>

namespace thinobs::timeline {

using Clock = std::chrono::steady_clock;

struct Span {
  std::string lane;  // "host", or "device" for an OpenCL command
  std::string what;  // the step, or the command's name
  Clock::time_point begin, end;
};

void start();             // clears what was recorded and records from now
std::vector<Span> stop();  // stops; what was recorded, in the order recorded
bool recording();
void record(const char* lane, const char* what, Clock::time_point begin, Clock::time_point end);

}  // namespace thinobs::timeline
