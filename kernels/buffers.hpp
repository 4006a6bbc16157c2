#pragma once
// What the OpenCL stages share: device buffers that grow and are kept, the
// one in-order queue their commands go to (with each command's device time
// when profiling), and the edge maps kept on the device between stages.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "kernels/backend.hpp"
#include "kernels/program.hpp"
#include "stages/stages.hpp"

namespace thinobs::opencl {

// What a view's edge kernels tell the host in one read (its layout: kernels/types.h).
struct EdgeStatus {
  int edges = 0, strong = 0;
  int grew = 0;  // the last pass of the last hysteresis round added a pixel
};

inline std::size_t round_up(std::size_t n, std::size_t multiple) { return (n + multiple - 1) / multiple * multiple; }

// A device buffer that grows to what is asked of it and is otherwise kept.
class Buffer {
 public:
  cl::Buffer& at_least(const cl::Context& context, std::size_t bytes) {
    bytes = bytes ? bytes : 1;
    if (bytes > size_) buffer_ = cl::Buffer(context, CL_MEM_READ_WRITE, bytes), size_ = bytes;
    return buffer_;
  }
  cl::Buffer& operator()() { return buffer_; }

 private:
  cl::Buffer buffer_;
  std::size_t size_ = 0;
};

struct Kernel {
  Kernel(const cl::Program& program, const char* function) : kernel(program, function), name(function) {}
  cl::Kernel kernel;
  std::string name;
};

// The stages' one in-order queue. Every stage ends with a blocking read: the
// host memory that non-blocking writes read from outlives them.
class Queue {
 public:
  Queue(const Program& p, bool profile)
      : p_(p), queue_(p.context, p.device.device, profile ? CL_QUEUE_PROFILING_ENABLE : 0), profile_(profile) {}

  const Program& program() const { return p_; }
  const cl::Context& context() const { return p_.context; }
  cl::CommandQueue& queue() { return queue_; }

  // Each command's event, when profiling, under the name it is summed by
  // (a plain string: naming a command must not allocate on the hot path).
  cl::Event* event(const char* what);
  void write(const char* what, cl::Buffer& b, std::size_t bytes, const void* data, cl_bool blocking = CL_FALSE,
             std::size_t offset = 0) {
    if (bytes) queue_.enqueueWriteBuffer(b, blocking, offset, bytes, data, nullptr, event(what));
  }
  void read(const char* what, cl::Buffer& b, std::size_t bytes, void* data, cl_bool blocking = CL_FALSE) {
    if (bytes) queue_.enqueueReadBuffer(b, blocking, 0, bytes, data, nullptr, event(what));
  }
  // A per-pixel kernel: a work-item for each pixels_per_item pixels of a row.
  template <typename... Args>
  void run_2d(Kernel& k, int W, int H, Args&&... args) {
    set_args(k.kernel, 0, std::forward<Args>(args)...);
    const std::size_t items = (static_cast<std::size_t>(W) + p_.pixels_per_item - 1) / p_.pixels_per_item;
    queue_.enqueueNDRangeKernel(k.kernel, cl::NullRange,
                                cl::NDRange(round_up(items, p_.local_x), round_up(H, p_.local_y)),
                                cl::NDRange(p_.local_x, p_.local_y), nullptr, event(k.name.c_str()));
  }
  // A kernel whose work-items each walk a row, a column or a segment.
  template <typename... Args>
  void run_walks(Kernel& k, int n, Args&&... args) {
    set_args(k.kernel, 0, std::forward<Args>(args)...);
    queue_.enqueueNDRangeKernel(k.kernel, cl::NullRange, cl::NDRange(round_up(n, p_.local_walk)),
                                cl::NDRange(p_.local_walk), nullptr, event(k.name.c_str()));
  }
  static void set_args(cl::Kernel&, int) {}
  template <typename T, typename... Rest>
  static void set_args(cl::Kernel& k, int i, T&& first, Rest&&... rest) {
    k.setArg(i, std::forward<T>(first));
    set_args(k, i + 1, std::forward<Rest>(rest)...);
  }
  // The queue is idle here (a stage ends with a blocking read): sum the events' times.
  void settle();
  const std::vector<DeviceTime>& times() const { return times_; }

 private:
  const Program& p_;
  cl::CommandQueue queue_;
  bool profile_;
  std::vector<std::pair<std::string, cl::Event>> pending_;
  std::vector<DeviceTime> times_;
};

// An edge map on the device: its mask, index and list, and what identifies
// the host map it is a copy of.
struct DeviceMap {
  std::uint64_t tag = 0;  // 0: none; tags grow, so the least is the map made longest ago
  int W = 0, H = 0;
  std::size_t n = 0;
  EdgePixel first{}, last{};
  bool raster_order = true;  // the edge list is (the searches' row runs rely on it)
  Buffer mask, index, edges;
  Buffer bits, before;  // the search's view of the map (kernels/edges.cl's row_bits)
};

// The maps the edge kernels made stay on the device, the one made longest ago
// making room: the distance transform and the searches (into the right view
// and the frame the temporal search looks back to) then upload no map.
// (Least recently used had let the maps searched in the last frames, never
// searched again, outlive the one searched next: mono uploaded its earlier
// frame every frame.)
class DeviceMaps {
 public:
  DeviceMap& oldest();
  // `map` now holds `out` (just read back from it): both get a new tag.
  void keep(DeviceMap& map, EdgeMap& out);
  // The device copy of a host map: kept when its tag, size and ends agree
  // (a map changed by hand without resetting its tag is caught most of the
  // time by its size or ends), else uploaded into a map that is not kept.
  DeviceMap& on_device(const EdgeMap& kept, Queue& queue);

 private:
  // Enough for the detector's maps: the last frames' left views as far back
  // as the temporal search looks, and their right views, which make room
  // only by age (stereo, 8 frames back: 18; mono, 10 back: 11).
  std::array<DeviceMap, 20> resident_;
  DeviceMap uploaded_;
  EdgeMap host_pixels_;  // an upload's pixels made from its list
  std::vector<std::uint32_t> upload_bits_;
  std::vector<int> upload_before_;
};

}  // namespace thinobs::opencl
