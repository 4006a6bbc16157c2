#pragma once
// A recorded timeline (stages/timeline.hpp) as people read it: a trace that
// Perfetto (ui.perfetto.dev) and chrome://tracing open, a picture of its
// lanes, and how much of the frames' time the device was busy.
#include <filesystem>
#include <vector>

#include "stages/timeline.hpp"

namespace thinobs::bench {

struct DeviceShare {
  int frames = 0;
  double frame_ms = 0;   // the frames' time, a frame
  double busy_ms = 0;    // of it, with a device command running
};
DeviceShare device_share(const std::vector<timeline::Span>& spans);

// Each host step's time a frame and the device's busy time inside it, a
// line each in the order first recorded.
void write_step_table(const std::vector<timeline::Span>& spans, const std::filesystem::path& file);
// Trace Event Format JSON: a lane a row, times in microseconds from the first span.
void write_trace(const std::vector<timeline::Span>& spans, const std::filesystem::path& file);
// The lanes as rows of boxes, a step's name in its box where it fits, a
// millisecond scale below.
void draw_timeline(const std::vector<timeline::Span>& spans, const std::filesystem::path& file);

}  // namespace thinobs::bench
