#include "kernels/buffers.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>

#include "stages/timeline.hpp"

namespace thinobs::opencl {

namespace {

// The kernels' structs (kernels/types.h) are these, field for field.
static_assert(sizeof(EdgePixel) == 28 && offsetof(EdgePixel, sx) == 8 && offsetof(EdgePixel, magnitude) == 24);
static_assert(sizeof(SearchRequest) == 32 && offsetof(SearchRequest, t_min) == 16 && offsetof(SearchRequest, gy) == 28);
static_assert(sizeof(SearchResult) == 12 && offsetof(SearchResult, variance) == 8);
static_assert(sizeof(EdgeStatus) == 12 && offsetof(EdgeStatus, grew) == 8);

template <typename M>
M continuous(const M& m) {
  return m.isContinuous() ? m : M(m.clone());
}

bool same_pixel(const EdgePixel& a, const EdgePixel& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

cl::Event* Queue::event(const char* what) {
  if (!profile_) return nullptr;
  pending_.emplace_back(what, cl::Event());
  return &pending_.back().second;
}

void Queue::settle() {
  // On a timeline being recorded, the device's clock moved onto the host's:
  // the last command (the stage's blocking read) ended just now.
  const bool on_timeline = timeline::recording() && !pending_.empty();
  const auto now = timeline::Clock::now();
  const cl_ulong last_end = on_timeline ? pending_.back().second.getProfilingInfo<CL_PROFILING_COMMAND_END>() : 0;
  const auto host_time = [&](cl_ulong device_ns) {
    return now - std::chrono::duration_cast<timeline::Clock::duration>(std::chrono::nanoseconds(last_end - device_ns));
  };
  for (auto& entry : pending_) {
    const auto& what = entry.first;  // a plain name: C++17 lambdas cannot capture a structured binding
    auto& e = entry.second;
    const cl_ulong start = e.getProfilingInfo<CL_PROFILING_COMMAND_START>(),
                   end = e.getProfilingInfo<CL_PROFILING_COMMAND_END>();
    auto t = std::find_if(times_.begin(), times_.end(), [&](const DeviceTime& d) { return d.what == what; });
    if (t == times_.end()) t = times_.insert(times_.end(), DeviceTime{what, 0, 0.0});
    t->commands += 1, t->ms += 1e-6 * static_cast<double>(end - start);
    if (on_timeline) timeline::record("device", what.c_str(), host_time(start), host_time(end));
  }
  pending_.clear();
}

DeviceMap& DeviceMaps::oldest() {
  return *std::min_element(resident_.begin(), resident_.end(),
                           [](const DeviceMap& a, const DeviceMap& b) { return a.tag < b.tag; });
}

void DeviceMaps::keep(DeviceMap& map, EdgeMap& out) {
  static std::atomic<std::uint64_t> tags{0};  // unique in the process, whichever backend made the map
  map.tag = out.device_tag = ++tags;
  map.W = out.mask.cols, map.H = out.mask.rows, map.n = out.edges.size();
  map.raster_order = true;  // list_edges writes the rows in order
  if (map.n) map.first = out.edges.front(), map.last = out.edges.back();
}

DeviceMap& DeviceMaps::on_device(const EdgeMap& kept, Queue& queue) {
  for (DeviceMap& d : resident_)
    if (kept.device_tag != 0 && d.tag == kept.device_tag && d.W == kept.mask.cols && d.H == kept.mask.rows &&
        d.n == kept.edges.size() &&
        (d.n == 0 || (same_pixel(d.first, kept.edges.front()) && same_pixel(d.last, kept.edges.back())))) {
      return d;
    }
  // Not here (any more): uploaded, its pixels made from its list if they stayed on the device.
  const EdgeMap& m = with_host_pixels(kept, host_pixels_);
  const cl::Context& c = queue.context();
  const cv::Mat1b mask = continuous(m.mask);
  const cv::Mat1i index = continuous(m.index);
  const std::size_t pixels = mask.total(), bytes = m.edges.size() * sizeof(EdgePixel);
  queue.write("write edge map", uploaded_.mask.at_least(c, pixels), pixels, mask.data);
  queue.write("write edge index", uploaded_.index.at_least(c, pixels * 4), pixels * 4, index.data);
  // Blocking: mask and index may be copies that end with this function.
  queue.write("write edge list", uploaded_.edges.at_least(c, bytes), bytes, m.edges.data(), CL_TRUE);
  const auto not_after = [](const EdgePixel& a, const EdgePixel& b) {
    return !(a.y < b.y || (a.y == b.y && a.x < b.x));
  };
  uploaded_.raster_order = std::adjacent_find(m.edges.begin(), m.edges.end(), not_after) == m.edges.end();
  // The bits and counts row_bits would make (a list out of raster order: the index map instead).
  const std::size_t words = (static_cast<std::size_t>(mask.cols) + 31) / 32, cells = words * mask.rows;
  upload_bits_.assign(cells, 0u);
  upload_before_.resize(cells);
  if (uploaded_.raster_order)
    for (const EdgePixel& e : m.edges) upload_bits_[e.y * words + e.x / 32] |= 1u << (e.x % 32);
  int before = 0;
  for (std::size_t w = 0; w < cells; ++w) upload_before_[w] = before, before += __builtin_popcount(upload_bits_[w]);
  queue.write("write edge bits", uploaded_.bits.at_least(c, cells * 4), cells * 4, upload_bits_.data());
  queue.write("write edge bits", uploaded_.before.at_least(c, cells * 4), cells * 4, upload_before_.data(), CL_TRUE);
  return uploaded_;
}

}  // namespace thinobs::opencl
