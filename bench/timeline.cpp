#include "bench/timeline.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace thinobs::bench {

namespace {

using timeline::Span;

double ms_between(timeline::Clock::time_point a, timeline::Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

timeline::Clock::time_point first_begin(const std::vector<Span>& spans) {
  auto t = spans.empty() ? timeline::Clock::time_point{} : spans.front().begin;
  for (const Span& s : spans) t = std::min(t, s.begin);
  return t;
}

// Lanes in a fixed order: the frames, the host's steps, the device's commands.
int lane_row(const std::string& lane) { return lane == "frame" ? 0 : lane == "host" ? 1 : 2; }

// The device's busy time inside a span: the in-order queue runs one command
// at a time, so their parts inside it add up.
double busy_ms_in(const std::vector<Span>& spans, const Span& within) {
  double ms = 0;
  for (const Span& d : spans)
    if (d.lane == "device") ms += std::max(0.0, ms_between(std::max(d.begin, within.begin), std::min(d.end, within.end)));
  return ms;
}

}  // namespace

DeviceShare device_share(const std::vector<Span>& spans) {
  DeviceShare share;
  for (const Span& f : spans) {
    if (f.lane != "frame") continue;
    ++share.frames;
    share.frame_ms += ms_between(f.begin, f.end);
    share.busy_ms += busy_ms_in(spans, f);
  }
  if (share.frames) share.frame_ms /= share.frames, share.busy_ms /= share.frames;
  return share;
}

void write_step_table(const std::vector<Span>& spans, const std::filesystem::path& file) {
  std::vector<std::pair<std::string, std::pair<double, double>>> steps;  // step: its ms, the device's busy ms
  for (const Span& s : spans) {
    if (s.lane != "host") continue;
    auto it = std::find_if(steps.begin(), steps.end(), [&](const auto& e) { return e.first == s.what; });
    if (it == steps.end()) it = steps.insert(steps.end(), {s.what, {0.0, 0.0}});
    it->second.first += ms_between(s.begin, s.end);
    it->second.second += busy_ms_in(spans, s);
  }
  const double frames = std::max(1, device_share(spans).frames);
  std::ofstream out(file);
  out << "host step, ms a frame, device busy in it (ms a frame)\n";
  for (const auto& [step, ms] : steps) out << step << ", " << ms.first / frames << ", " << ms.second / frames << "\n";
  if (!out) throw std::runtime_error(file.string() + ": cannot write the table");
}

void write_trace(const std::vector<Span>& spans, const std::filesystem::path& file) {
  const auto t0 = first_begin(spans);
  nlohmann::json events = nlohmann::json::array();
  for (const char* lane : {"frame", "host", "device"})
    events.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", 1}, {"tid", lane_row(lane)}, {"args", {{"name", lane}}}});
  for (const Span& s : spans)
    events.push_back({{"name", s.what}, {"cat", s.lane}, {"ph", "X"}, {"pid", 1}, {"tid", lane_row(s.lane)},
                      {"ts", 1000 * ms_between(t0, s.begin)}, {"dur", 1000 * ms_between(s.begin, s.end)}});
  std::ofstream out(file);
  out << nlohmann::json{{"traceEvents", events}, {"displayTimeUnit", "ms"}}.dump(1) << "\n";
  if (!out) throw std::runtime_error(file.string() + ": cannot write the trace");
}

void draw_timeline(const std::vector<Span>& spans, const std::filesystem::path& file) {
  const auto t0 = first_begin(spans);
  double total_ms = 0;
  for (const Span& s : spans) total_ms = std::max(total_ms, ms_between(t0, s.end));
  // A colour a name, the same in every frame.
  std::map<std::string, cv::Scalar> colours;
  const cv::Scalar palette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148},
                                {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
  for (const Span& s : spans)
    if (s.lane != "frame") colours.emplace(s.what, palette[colours.size() % std::size(palette)]);
  const int label_w = 70, width = 1800, row_h = 44, rows = 3, scale_h = 30, legend_w = 290, legend_h = 18;
  const int legend_columns = (width - label_w) / legend_w;
  const int legend_rows = (static_cast<int>(colours.size()) + legend_columns - 1) / legend_columns;
  const double px_per_ms = (width - label_w - 10) / std::max(total_ms, 1e-3);
  cv::Mat3b img(rows * row_h + scale_h + legend_rows * legend_h + 8, width, cv::Vec3b(255, 255, 255));
  const char* names[rows] = {"frame", "host", "device"};
  for (int r = 0; r < rows; ++r)
    cv::putText(img, names[r], {6, r * row_h + row_h / 2 + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1, cv::LINE_AA);
  for (const Span& s : spans) {
    const cv::Scalar c = s.lane == "frame" ? cv::Scalar(225, 225, 225) : colours.at(s.what);
    const int r = lane_row(s.lane);
    const int x0 = label_w + static_cast<int>(ms_between(t0, s.begin) * px_per_ms);
    const int x1 = std::max(x0 + 1, label_w + static_cast<int>(ms_between(t0, s.end) * px_per_ms));
    const cv::Rect box(x0, r * row_h + 4, x1 - x0, row_h - 8);
    cv::rectangle(img, box, c, cv::FILLED);
    int base = 0;
    const cv::Size text = cv::getTextSize(s.what, cv::FONT_HERSHEY_SIMPLEX, 0.35, 1, &base);
    const cv::Scalar ink = s.lane == "frame" ? cv::Scalar(0, 0, 0) : cv::Scalar(255, 255, 255);  // on light grey: black
    if (text.width + 4 <= box.width)
      cv::putText(img, s.what, {x0 + 2, box.y + box.height / 2 + text.height / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.35, ink,
                  1, cv::LINE_AA);
  }
  const double tick = total_ms > 40 ? 10 : total_ms > 8 ? 2 : 1;
  for (double t = 0; t <= total_ms; t += tick) {
    const int x = label_w + static_cast<int>(t * px_per_ms), y = rows * row_h;
    cv::line(img, {x, y}, {x, y + 6}, {0, 0, 0});
    cv::putText(img, std::to_string(static_cast<int>(t)) + " ms", {x + 2, y + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {0, 0, 0}, 1, cv::LINE_AA);
  }
  int k = 0;  // the legend: colours repeat, names tell
  for (const auto& [name, colour] : colours) {
    const int x = label_w + (k % legend_columns) * legend_w, y = rows * row_h + scale_h + (k / legend_columns) * legend_h;
    cv::rectangle(img, cv::Rect(x, y + 4, 12, 12), colour, cv::FILLED);
    cv::putText(img, name, {x + 16, y + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
    ++k;
  }
  if (!cv::imwrite(file.string(), img)) throw std::runtime_error(file.string() + ": cannot write the picture");
}

}  // namespace thinobs::bench
