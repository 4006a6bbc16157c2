// The host glue of the OpenCL kernels: buffers made once for an image size and
// reused, the stages enqueued in order on one in-order queue, outputs read
// back into the host's EdgeMap, DistanceField and SearchResult. The inputs a
// stage takes from the host (an edge map, requests) are written for each call:
// the interface hands the backend host data, and on PoCL's CPU device a write
// is a copy in the same memory.
#include "host/opencl/backend.hpp"

#include <cstddef>
#include <utility>

#include "host/opencl/program.hpp"
#include "ref/search.hpp"

namespace thinobs {

namespace {

// The kernels' structs (kernels/types.cl) are these, field for field.
static_assert(sizeof(EdgePixel) == 28 && offsetof(EdgePixel, sx) == 8 && offsetof(EdgePixel, magnitude) == 24);
static_assert(sizeof(SearchRequest) == 32 && offsetof(SearchRequest, t_min) == 16 && offsetof(SearchRequest, gy) == 28);
static_assert(sizeof(SearchResult) == 12 && offsetof(SearchResult, variance) == 8);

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

class OpenClBackend final : public Backend {
 public:
  explicit OpenClBackend(const opencl::Program& p)
      : p_(p),
        queue_(p.context, p.device.device),
        blur_rows_(p.program, "blur_rows"),
        blur_columns_(p.program, "blur_columns"),
        classify_(p.program, "classify"),
        hysteresis_(p.program, "hysteresis_pass"),
        count_rows_(p.program, "count_row_edges"),
        row_offsets_(p.program, "row_offsets"),
        list_edges_(p.program, "list_edges"),
        distance_columns_(p.program, "distance_columns"),
        distance_rows_(p.program, "distance_rows"),
        search_(p.program, "search_segments") {}

  std::string name() const override { return "opencl"; }
  std::string device() const override { return p_.device.platform_name + " / " + p_.device.name; }

  void edges(const cv::Mat1b& grey_in, const EdgePlan& plan, EdgeMap& out) override {
    const cv::Mat1b grey = grey_in.isContinuous() ? grey_in : grey_in.clone();
    const int W = grey.cols, H = grey.rows;
    const std::size_t pixels = grey.total();
    const cl::Context& c = p_.context;
    queue_.enqueueWriteBuffer(grey_.at_least(c, pixels), CL_FALSE, 0, pixels, grey.data);
    blur(plan.taps0, taps0_, W, H, b0_.at_least(c, pixels * 2));
    blur(plan.taps1, taps1_, W, H, b1_.at_least(c, pixels * 2));
    run_2d(classify_, W, H, b0_(), b1_(), W, H, plan.high_sq, plan.low_sq, level_.at_least(c, pixels),
           mask_[0].at_least(c, pixels));
    mask_[1].at_least(c, pixels);
    int final_mask = hysteresis(W, H);

    cl::Buffer& mask = mask_[final_mask]();
    run_1d(count_rows_, H, mask, level_(), W, H, row_edges_.at_least(c, H * 4), row_strong_.at_least(c, H * 4));
    run_1d(row_offsets_, 1, row_edges_(), row_strong_(), H, offsets_.at_least(c, H * 4), totals_.at_least(c, 8));
    run_1d(list_edges_, H, mask, b0_(), b1_(), W, H, offsets_(), static_cast<float>(EdgePlan::kGradientScale),
           index_.at_least(c, pixels * 4), edge_list_.at_least(c, pixels * sizeof(EdgePixel)));
    int totals[2] = {0, 0};
    queue_.enqueueReadBuffer(totals_(), CL_TRUE, 0, sizeof totals, totals);
    out.strong = totals[1];
    out.edges.resize(static_cast<std::size_t>(totals[0]));
    out.mask.create(H, W);
    out.index.create(H, W);
    if (totals[0] > 0)
      queue_.enqueueReadBuffer(edge_list_(), CL_FALSE, 0, out.edges.size() * sizeof(EdgePixel), out.edges.data());
    queue_.enqueueReadBuffer(mask, CL_FALSE, 0, pixels, out.mask.data);
    queue_.enqueueReadBuffer(index_(), CL_TRUE, 0, pixels * 4, out.index.data);
  }

  void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out) override {
    const int W = edges.mask.cols, H = edges.mask.rows;
    const std::size_t pixels = edges.mask.total();
    const cl::Context& c = p_.context;
    const int R = std::max(0, params.max_px);
    queue_.enqueueWriteBuffer(mask_[0].at_least(c, pixels), CL_FALSE, 0, pixels, edges.mask.data);
    queue_.enqueueWriteBuffer(index_.at_least(c, pixels * 4), CL_FALSE, 0, pixels * 4, edges.index.data);
    run_1d(distance_columns_, W, mask_[0](), W, H, R * R, col_sq_.at_least(c, pixels * 4),
           col_row_.at_least(c, pixels * 4));
    run_2d(distance_rows_, W, H, col_sq_(), col_row_(), index_(), W, H, R, squared_.at_least(c, pixels * 4),
           nearest_.at_least(c, pixels * 4));
    out.squared.create(H, W);
    out.nearest.create(H, W);
    queue_.enqueueReadBuffer(squared_(), CL_FALSE, 0, pixels * 4, out.squared.data);
    queue_.enqueueReadBuffer(nearest_(), CL_TRUE, 0, pixels * 4, out.nearest.data);
  }

  void search(const EdgeMap& target, const std::vector<SearchRequest>& requests, const SearchParams& params,
              std::vector<SearchResult>& out) override {
    out.resize(requests.size());
    if (requests.empty()) return;
    const int W = target.mask.cols, H = target.mask.rows;
    const std::size_t pixels = target.index.total();
    const cl::Context& c = p_.context;
    const ref::CandidateCheck check(params);
    const int n = static_cast<int>(requests.size());
    queue_.enqueueWriteBuffer(index_.at_least(c, pixels * 4), CL_FALSE, 0, pixels * 4, target.index.data);
    if (!target.edges.empty())
      queue_.enqueueWriteBuffer(edge_list_.at_least(c, target.edges.size() * sizeof(EdgePixel)), CL_FALSE, 0,
                                target.edges.size() * sizeof(EdgePixel), target.edges.data());
    edge_list_.at_least(c, sizeof(EdgePixel));
    queue_.enqueueWriteBuffer(requests_.at_least(c, n * sizeof(SearchRequest)), CL_FALSE, 0, n * sizeof(SearchRequest),
                              requests.data());
    run_1d(search_, n, index_(), edge_list_(), W, H, requests_(), n, check.ratio2(), check.cos_max2(),
           results_.at_least(c, n * sizeof(SearchResult)));
    queue_.enqueueReadBuffer(results_(), CL_TRUE, 0, n * sizeof(SearchResult), out.data());
  }

 private:
  template <typename... Args>
  void run_2d(cl::Kernel& k, int W, int H, Args&&... args) {
    set_args(k, 0, std::forward<Args>(args)...);
    queue_.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(round_up(W, p_.local_x), round_up(H, p_.local_y)),
                                cl::NDRange(p_.local_x, p_.local_y));
  }
  template <typename... Args>
  void run_1d(cl::Kernel& k, int n, Args&&... args) {
    set_args(k, 0, std::forward<Args>(args)...);
    queue_.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(round_up(n, p_.local_1d)), cl::NDRange(p_.local_1d));
  }
  static void set_args(cl::Kernel&, int) {}
  template <typename T, typename... Rest>
  static void set_args(cl::Kernel& k, int i, T&& first, Rest&&... rest) {
    k.setArg(i, std::forward<T>(first));
    set_args(k, i + 1, std::forward<Rest>(rest)...);
  }

  // One Gaussian: its taps (written when they change), rows, then columns.
  void blur(const std::vector<int>& taps, std::pair<Buffer, std::vector<int>>& kept, int W, int H, cl::Buffer& out) {
    const cl::Context& c = p_.context;
    if (kept.second != taps) {
      queue_.enqueueWriteBuffer(kept.first.at_least(c, taps.size() * 4), CL_TRUE, 0, taps.size() * 4, taps.data());
      kept.second = taps;
    }
    const int radius = static_cast<int>(taps.size()) / 2;
    const std::size_t pixels = static_cast<std::size_t>(W) * H;
    run_2d(blur_rows_, W, H, grey_(), W, H, kept.first(), radius, rows_.at_least(c, pixels * 4));
    run_2d(blur_columns_, W, H, rows_(), W, H, kept.first(), radius, out);
  }

  // Passes until one adds nothing; returns which mask buffer holds the result.
  int hysteresis(int W, int H) {
    const cl::Context& c = p_.context;
    cl::Buffer& changed = changed_.at_least(c, 4);
    const cl::NDRange global(round_up(W, p_.tile_w), round_up(H, p_.tile_h)), local(p_.tile_w, p_.tile_h);
    int in = 0;
    for (;;) {
      const int zero = 0;
      int grew = 0;
      queue_.enqueueWriteBuffer(changed, CL_FALSE, 0, 4, &zero);
      set_args(hysteresis_, 0, level_(), mask_[in](), W, H, mask_[1 - in](), changed);
      queue_.enqueueNDRangeKernel(hysteresis_, cl::NullRange, global, local);
      queue_.enqueueReadBuffer(changed, CL_TRUE, 0, 4, &grew);
      in = 1 - in;
      if (!grew) return in;
    }
  }

  const opencl::Program& p_;
  cl::CommandQueue queue_;
  cl::Kernel blur_rows_, blur_columns_, classify_, hysteresis_, count_rows_, row_offsets_, list_edges_,
      distance_columns_, distance_rows_, search_;
  Buffer grey_, rows_, b0_, b1_, level_, mask_[2], changed_, row_edges_, row_strong_, offsets_, totals_, index_,
      edge_list_, col_sq_, col_row_, squared_, nearest_, requests_, results_;
  std::pair<Buffer, std::vector<int>> taps0_, taps1_;
};

}  // namespace

std::unique_ptr<Backend> make_opencl_backend(const std::string& device_spec) {
  return std::make_unique<OpenClBackend>(opencl::program_for(opencl::choose_device(device_spec)));
}

}  // namespace thinobs
