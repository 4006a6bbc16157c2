// The host glue of the OpenCL kernels: buffers made once for an image size and
// reused, the stages enqueued in order on one in-order queue, outputs read
// back into the host's EdgeMap, DistanceField and SearchResult. The edge maps
// it made stay on the device (DeviceMap), so that the distance transform and
// the searches upload only their requests; a map from elsewhere is uploaded.
// Every stage ends with a blocking read: the host memory that non-blocking
// writes read from outlives them.
#include "host/opencl/backend.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <cstddef>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <utility>

#include <opencv2/core.hpp>

#include "host/opencl/program.hpp"
#include "ref/search.hpp"

namespace thinobs {

namespace {

// The kernels' structs (kernels/types.h) are these, field for field.
static_assert(sizeof(EdgePixel) == 28 && offsetof(EdgePixel, sx) == 8 && offsetof(EdgePixel, magnitude) == 24);
static_assert(sizeof(SearchRequest) == 32 && offsetof(SearchRequest, t_min) == 16 && offsetof(SearchRequest, gy) == 28);
static_assert(sizeof(SearchResult) == 12 && offsetof(SearchResult, variance) == 8);

// What a view's edge kernels tell the host (its layout: kernels/types.h).
struct EdgeStatus {
  int edges = 0, strong = 0;
  int grew = 0;  // the last pass of the last hysteresis round added a pixel
};
static_assert(sizeof(EdgeStatus) == 12 && offsetof(EdgeStatus, grew) == 8);

std::size_t round_up(std::size_t n, std::size_t multiple) { return (n + multiple - 1) / multiple * multiple; }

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

class OpenClBackend final : public Backend {
 public:
  OpenClBackend(const opencl::Program& p, bool profile)
      : p_(p),
        queue_(p.context, p.device.device, profile ? CL_QUEUE_PROFILING_ENABLE : 0),
        profile_(profile),
        blur_rows_(p.program, "blur_rows"),
        blur_columns_(p.program, "blur_columns"),
        classify_(p.program, "classify"),
        boost_lines_(p.program, "boost_lines"),
        hysteresis_(p.program, "hysteresis_pass"),
        count_rows_(p.program, "count_row_edges"),
        list_edges_(p.program, "list_edges"),
        distance_columns_(p.program, "distance_columns"),
        distance_rows_(p.program, "distance_rows"),
        search_(p.program, "search_segments"),
        blur_strips_(p.pixels_per_item > 1 ? std::optional<Kernel>(std::in_place, p.program, "blur_strips")
                                           : std::nullopt) {}

  const std::vector<DeviceTime>& device_times() const { return times_; }

  std::string name() const override { return "opencl"; }
  std::string device() const override { return p_.device.platform_name + " / " + p_.device.name; }
  bool runs_own_cpu_threads() const override { return p_.device.type == "CPU"; }
  bool keep_pixels_on_device(bool wanted) override { return pixels_on_device_ = wanted; }

  void edges(const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out) override {
    start_edges(grey, plan, out);
    finish_edges(out);
  }

  // Everything is enqueued without waiting: the blurs, the classification,
  // a first round of hysteresis passes, the edges listed as if it sufficed.
  void start_edges(const cv::Mat1b& grey_in, const EdgePlan& plan, EdgeMap& out) override {
    if (started_.out) {  // started and never finished (the caller threw in between): dropped
      queue_.finish();
      settle();
      started_ = {};
    }
    const int W = grey_in.cols, H = grey_in.rows;
    const std::size_t pixels = grey_in.total();
    const cl::Context& c = p_.context;
    out.device_tag = 0;  // out is not that map until finish_edges
    started_ = {nullptr, W, H, &out};
    if (pixels == 0) {  // no work-items to launch
      out.mask.create(H, W), out.index.create(H, W), out.edges.clear(), out.strong = 0, out.host_pixels = true;
      return;
    }
    DeviceMap& map = oldest();
    map.tag = 0;  // its old map is gone from here on
    started_.map = &map;
    // The one-pass blur reads its rows padded (kernels/edges.cl's blur_strips).
    // The non-blocking write reads the copy after this returns.
    const bool strips = one_pass_blur(plan);
    if (strips) {
      const int pad = opencl::Program::kMaxBlurRadius;
      const int last_strip = static_cast<int>(round_up(W, p_.pixels_per_item)) - W;
      // Isolated: a view's border is its own edge, not its parent's pixels.
      cv::copyMakeBorder(grey_in, grey_kept_, 0, 0, pad, pad + last_strip, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
    } else {
      grey_in.copyTo(grey_kept_);
    }
    write("write image", grey_.at_least(c, grey_kept_.total()), grey_kept_.total(), grey_kept_.data);
    blur(plan, W, H, strips);
    run_2d(classify_, W, H, b0_(), b1_(), W, H, plan.high_sq, plan.low_sq, level_.at_least(c, pixels),
           map.mask.at_least(c, pixels), crossings_.at_least(c, pixels), status_.at_least(c, sizeof(EdgeStatus)));
    if (plan.line_boost)
      run_2d(boost_lines_, W, H, b0_(), crossings_(), W, H, plan.high_sq, plan.low_sq, plan.boost_floor_sq, level_(),
             map.mask());
    hysteresis_round(W, H, map, 0);
    list_edges(W, H, map);
  }

  // Rounds of passes until the last pass of one adds nothing (listing the
  // edges again after them), then the reads.
  void finish_edges(EdgeMap& out) override {
    if (started_.out != &out) throw std::logic_error("opencl backend: finish_edges for a map that was not started");
    const Started started = started_;
    started_ = {};
    if (!started.map) return;  // an empty image, done in start_edges
    DeviceMap& map = *started.map;
    const int W = started.W, H = started.H;
    const std::size_t pixels = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
    const cl::Context& c = p_.context;
    // The first round's count comes back with its flag (one read): it is
    // the count whenever that round left the mask stable, as it nearly always does.
    EdgeStatus status;
    read("read edge count and flag", status_(), sizeof status, &status, CL_TRUE);
    if (status.grew) {
      for (int pass = kPassesPerRound; status.grew; pass += kPassesPerRound) {
        hysteresis_round(W, H, map, pass);
        read("read edge count and flag", status_(), sizeof status, &status, CL_TRUE);
      }
      list_edges(W, H, map);
      read("read edge count and flag", status_(), sizeof status, &status, CL_TRUE);
    }
    const std::size_t n = static_cast<std::size_t>(status.edges), bytes = n * sizeof(EdgePixel);
    out.strong = status.strong;
    out.edges.resize(n);
    out.mask.create(H, W);
    out.index.create(H, W);
    // The map keeps an edge list of its own size; the list kernel's buffer holds a whole image's worth.
    if (bytes)
      queue_.enqueueCopyBuffer(edge_scratch_(), map.edges.at_least(c, bytes), 0, 0, bytes, nullptr,
                               event("copy edge list"));
    out.host_pixels = !pixels_on_device_;
    if (pixels_on_device_) {
      read("read edge list", edge_scratch_(), bytes, out.edges.data(), CL_TRUE);
    } else {
      read("read edge list", edge_scratch_(), bytes, out.edges.data());
      read("read edge map", map.mask(), pixels, out.mask.data);
      read("read edge index", map.index(), pixels * 4, out.index.data, CL_TRUE);
    }
    settle();
    keep(map, out);
  }

  void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out) override {
    const int W = edges.mask.cols, H = edges.mask.rows;
    const std::size_t pixels = edges.mask.total();
    const cl::Context& c = p_.context;
    const int R = std::max(0, params.max_px);
    out.squared.create(H, W);
    out.nearest.create(H, W);
    if (pixels == 0) return;
    DeviceMap& map = on_device(edges);
    const int column_items = (W + p_.pixels_per_item - 1) / p_.pixels_per_item;
    // The columns' rows padded by a vector each side (kernels/distance.cl), a whole number of vectors.
    const int pitch = static_cast<int>(round_up(W, p_.pixels_per_item)) + 2 * p_.pixels_per_item;
    const std::size_t padded = static_cast<std::size_t>(pitch) * H;
    run_walks(distance_columns_, column_items, map.mask(), map.index(), W, H, R * R, pitch,
              col_sq_.at_least(c, padded * 4), col_row_.at_least(c, pixels * 4), col_edge_.at_least(c, padded * 4));
    run_2d(distance_rows_, W, H, col_sq_(), col_edge_(), W, H, R, pitch, squared_.at_least(c, pixels * 4),
           nearest_.at_least(c, pixels * 4));
    read("read distances", squared_(), pixels * 4, out.squared.data);
    read("read nearest edges", nearest_(), pixels * 4, out.nearest.data, CL_TRUE);
    settle();
  }

  void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
              std::vector<SearchResult>& out, std::vector<float>* listed) override {
    out.resize(requests.size());
    const std::size_t K = static_cast<std::size_t>(std::max(0, params.max_listed));
    if (K) listed->resize(requests.size() * K);
    if (requests.empty()) return;
    const int W = target.index.cols, H = target.index.rows;
    const std::size_t n = requests.size();
    const cl::Context& c = p_.context;
    const ref::CandidateCheck check(params);
    DeviceMap& map = on_device(target);
    write("write requests", requests_.at_least(c, n * sizeof(SearchRequest)), n * sizeof(SearchRequest),
          requests.data());
    // The listed positions' buffer is there (a float at least) even when none are listed.
    cl::Buffer& listed_buffer = listed_.at_least(c, std::max<std::size_t>(1, n * K) * sizeof(float));
    run_walks(search_, static_cast<int>(n), map.index(), map.bits(), map.before(), map.edges(),
              map.raster_order ? 1 : 0, W, H, requests_(), static_cast<int>(n), check.ratio2(), check.cos_max2(),
              std::max(0, params.row_band), static_cast<int>(K), listed_buffer, results_.at_least(c, n * sizeof(SearchResult)));
    if (K) read("read listed positions", listed_(), n * K * sizeof(float), listed->data());
    read("read results", results_(), n * sizeof(SearchResult), out.data(), CL_TRUE);
    settle();
  }

 private:
  template <typename M>
  static M continuous(const M& m) {
    return m.isContinuous() ? m : M(m.clone());
  }

  // Each command's event, when profiling, under the name it is summed by
  // (a plain string: naming a command must not allocate on the hot path).
  cl::Event* event(const char* what) {
    if (!profile_) return nullptr;
    pending_.emplace_back(what, cl::Event());
    return &pending_.back().second;
  }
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
    queue_.enqueueNDRangeKernel(k.kernel, cl::NullRange, cl::NDRange(round_up(items, p_.local_x), round_up(H, p_.local_y)),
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
  void settle() {
    for (auto& entry : pending_) {
      const auto& what = entry.first;  // a plain name: C++17 lambdas cannot capture a structured binding
      auto& e = entry.second;
      const double ms = 1e-6 * static_cast<double>(e.getProfilingInfo<CL_PROFILING_COMMAND_END>() -
                                                   e.getProfilingInfo<CL_PROFILING_COMMAND_START>());
      auto t = std::find_if(times_.begin(), times_.end(), [&](const DeviceTime& d) { return d.what == what; });
      if (t == times_.end()) t = times_.insert(times_.end(), DeviceTime{what, 0, 0.0});
      t->commands += 1, t->ms += ms;
    }
    pending_.clear();
  }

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

  // The maps edges() made stay on the device, the one made longest ago
  // making room: the distance transform and the searches (into the right
  // view and the frame the temporal search looks back to) then upload no
  // map. (Least recently used had let the maps searched in the last frames,
  // never searched again, outlive the one searched next: mono uploaded its
  // earlier frame every frame.)
  DeviceMap& oldest() {
    return *std::min_element(resident_.begin(), resident_.end(),
                             [](const DeviceMap& a, const DeviceMap& b) { return a.tag < b.tag; });
  }
  void keep(DeviceMap& map, EdgeMap& out) {
    static std::atomic<std::uint64_t> tags{0};  // unique in the process, whichever backend made the map
    map.tag = out.device_tag = ++tags;
    map.W = out.mask.cols, map.H = out.mask.rows, map.n = out.edges.size();
    map.raster_order = true;  // list_edges writes the rows in order
    if (map.n) map.first = out.edges.front(), map.last = out.edges.back();
  }
  static bool same_pixel(const EdgePixel& a, const EdgePixel& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

  // The device copy of a host map: kept when its tag, size and ends agree
  // (a map changed by hand without resetting its tag is caught most of the
  // time by its size or ends), else uploaded into a map that is not kept.
  DeviceMap& on_device(const EdgeMap& kept) {
    for (DeviceMap& d : resident_)
      if (kept.device_tag != 0 && d.tag == kept.device_tag && d.W == kept.mask.cols && d.H == kept.mask.rows &&
          d.n == kept.edges.size() &&
          (d.n == 0 || (same_pixel(d.first, kept.edges.front()) && same_pixel(d.last, kept.edges.back())))) {
        return d;
      }
    // Not here (any more): uploaded, its pixels made from its list if they stayed on the device.
    const EdgeMap& m = with_host_pixels(kept, host_pixels_);
    const cl::Context& c = p_.context;
    const cv::Mat1b mask = continuous(m.mask);
    const cv::Mat1i index = continuous(m.index);
    const std::size_t pixels = mask.total(), bytes = m.edges.size() * sizeof(EdgePixel);
    write("write edge map", uploaded_.mask.at_least(c, pixels), pixels, mask.data);
    write("write edge index", uploaded_.index.at_least(c, pixels * 4), pixels * 4, index.data);
    // Blocking: mask and index may be copies that end with this function.
    write("write edge list", uploaded_.edges.at_least(c, bytes), bytes, m.edges.data(), CL_TRUE);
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
    write("write edge bits", uploaded_.bits.at_least(c, cells * 4), cells * 4, upload_bits_.data());
    write("write edge bits", uploaded_.before.at_least(c, cells * 4), cells * 4, upload_before_.data(), CL_TRUE);
    return uploaded_;
  }

  // Both Gaussians fit blur_strips' ring (a CPU's kernels).
  bool one_pass_blur(const EdgePlan& plan) const {
    return blur_strips_ && static_cast<int>(std::max(plan.taps0.size(), plan.taps1.size())) / 2 <=
                               opencl::Program::kMaxBlurRadius;
  }
  // The two Gaussians: their taps (written when they change), then one pass
  // down strips of the padded image, or rows, then columns.
  void blur(const EdgePlan& plan, int W, int H, bool strips) {
    const cl::Context& c = p_.context;
    for (const auto& [taps, kept] : {std::pair{&plan.taps0, &taps0_}, std::pair{&plan.taps1, &taps1_}})
      if (kept->second != *taps) {
        kept->second = *taps;
        write("write taps", kept->first.at_least(c, taps->size() * 4), taps->size() * 4, kept->second.data());
      }
    const int r0 = static_cast<int>(plan.taps0.size()) / 2, r1 = static_cast<int>(plan.taps1.size()) / 2;
    const std::size_t pixels = static_cast<std::size_t>(W) * H;
    if (strips) {
      run_walks(*blur_strips_, (W + p_.pixels_per_item - 1) / p_.pixels_per_item, grey_(), grey_kept_.cols, W, H,
                taps0_.first(), r0, taps1_.first(), r1, b0_.at_least(c, pixels * 2), b1_.at_least(c, pixels * 2));
      return;
    }
    run_2d(blur_rows_, W, H, grey_(), W, H, taps0_.first(), r0, taps1_.first(), r1, rows_[0].at_least(c, pixels * 2),
           rows_[1].at_least(c, pixels * 2));
    run_2d(blur_columns_, W, H, rows_[0](), rows_[1](), W, H, taps0_.first(), r0, taps1_.first(), r1,
           b0_.at_least(c, pixels * 2), b1_.at_least(c, pixels * 2));
  }

  // Hysteresis goes in rounds of kPassesPerRound passes, with the flag of a
  // round's last pass read after it; rounds repeat until that pass adds
  // nothing. A round trip to the device costs more than a pass with nothing
  // to do (the serial kernel skips clean tiles), and a pass after a stable
  // one adds nothing, so the result is that of passes until stable.
  static constexpr int kPassesPerRound = 3;
  // One round from pass `first`, from and into map.mask; the first round's
  // flag was cleared by classify.
  void hysteresis_round(int W, int H, DeviceMap& map, int first) {
    const cl::Context& c = p_.context;
    cl::Buffer& status = status_.at_least(c, sizeof(EdgeStatus));
    static const int zero = 0;  // read by a non-blocking write after this returns
    const int tiles = ((W + p_.tile_w - 1) / p_.tile_w) * ((H + p_.tile_h - 1) / p_.tile_h);
    if (p_.serial_hysteresis)
      dirty_[0].at_least(c, tiles * 4), dirty_[1].at_least(c, tiles * 4);
    else
      mask_scratch_.at_least(c, static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
    for (int pass = first; pass < first + kPassesPerRound; ++pass) {
      const bool last = pass == first + kPassesPerRound - 1;
      if (last && first > 0) write("write hysteresis flag", status, 4, &zero, CL_FALSE, offsetof(EdgeStatus, grew));
      if (p_.serial_hysteresis) {  // in place, a work-group a tile so that the cores share them out
        set_args(hysteresis_.kernel, 0, level_(), map.mask(), W, H, pass == 0 ? 1 : 0, status, last ? 1 : 0,
                 dirty_[pass % 2](), dirty_[1 - pass % 2]());
        queue_.enqueueNDRangeKernel(hysteresis_.kernel, cl::NullRange, cl::NDRange(tiles), cl::NDRange(1), nullptr,
                                    event(hysteresis_.name.c_str()));
      } else {  // from one buffer into the other
        set_args(hysteresis_.kernel, 0, level_(), map.mask(), W, H, mask_scratch_(), status, last ? 1 : 0);
        queue_.enqueueNDRangeKernel(hysteresis_.kernel, cl::NullRange,
                                    cl::NDRange(round_up(W, p_.tile_w), round_up(H, p_.tile_h)),
                                    cl::NDRange(p_.tile_w, p_.tile_h), nullptr, event(hysteresis_.name.c_str()));
        std::swap(map.mask, mask_scratch_);  // the enqueued kernel keeps its buffers
      }
    }
  }
  // The edge counts a row, then the list in raster order, the index map and the bits.
  void list_edges(int W, int H, DeviceMap& map) {
    const cl::Context& c = p_.context;
    const std::size_t pixels = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
    const std::size_t cells = static_cast<std::size_t>((W + 31) / 32) * static_cast<std::size_t>(H);
    run_walks(count_rows_, H, map.mask(), level_(), W, H, row_edges_.at_least(c, H * 4), row_strong_.at_least(c, H * 4));
    run_walks(list_edges_, H, map.mask(), b0_(), b1_(), W, H, row_edges_(), row_strong_(),
              static_cast<float>(EdgePlan::kGradientScale), map.index.at_least(c, pixels * 4),
              edge_scratch_.at_least(c, pixels * sizeof(EdgePixel)), map.bits.at_least(c, cells * 4),
              map.before.at_least(c, cells * 4), status_.at_least(c, sizeof(EdgeStatus)));
  }

  const opencl::Program& p_;
  cl::CommandQueue queue_;
  bool profile_;
  std::vector<std::pair<std::string, cl::Event>> pending_;
  std::vector<DeviceTime> times_;
  Kernel blur_rows_, blur_columns_, classify_, boost_lines_, hysteresis_, count_rows_, list_edges_, distance_columns_,
      distance_rows_, search_;
  std::optional<Kernel> blur_strips_;  // the CPU shape's one-pass blur (pixels_per_item > 1)
  Buffer grey_, rows_[2], b0_, b1_, level_, mask_scratch_, dirty_[2], status_, row_edges_, row_strong_, edge_scratch_,
      col_sq_, col_row_, col_edge_, squared_, nearest_, requests_, results_, listed_, crossings_;
  // Enough for the detector's maps: the last frames' left views as far back
  // as the temporal search looks, and their right views, which make room
  // only by age (stereo, 8 frames back: 18; mono, 10 back: 11).
  std::array<DeviceMap, 20> resident_;
  DeviceMap uploaded_;
  bool pixels_on_device_ = false;  // the maps made leave their mask and index on the device
  EdgeMap host_pixels_;            // an upload's pixels made from its list
  std::vector<std::uint32_t> upload_bits_;
  std::vector<int> upload_before_;
  std::pair<Buffer, std::vector<int>> taps0_, taps1_;
  cv::Mat1b grey_kept_;
  // The view whose edges were started and are not finished.
  struct Started {
    DeviceMap* map = nullptr;
    int W = 0, H = 0;
    const EdgeMap* out = nullptr;
  } started_;
};

}  // namespace

std::unique_ptr<Backend> make_opencl_backend(const std::string& device_spec, opencl::KernelShape shape) {
  const char* profile = std::getenv(kProfileVariable);
  return std::make_unique<OpenClBackend>(opencl::program_for(opencl::choose_device(device_spec), shape),
                                         profile && std::string(profile) == "1");
}

std::vector<DeviceTime> opencl_device_times(const Backend& backend) {
  const auto* b = dynamic_cast<const OpenClBackend*>(&backend);
  return b ? b->device_times() : std::vector<DeviceTime>{};
}

}  // namespace thinobs
