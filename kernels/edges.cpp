#include "kernels/edges.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/core.hpp>

namespace thinobs::opencl {

namespace {

// Hysteresis goes in rounds of kPassesPerRound passes, with the flag of a
// round's last pass read after it; rounds repeat until that pass adds
// nothing. A round trip to the device costs more than a pass with nothing
// to do (the serial kernel skips clean tiles), and a pass after a stable
// one adds nothing, so the result is that of passes until stable.
constexpr int kPassesPerRound = 3;
static_assert(kPassesPerRound >= 2, "a round's first pass clears its flag, its last sets it: not one kernel");

}  // namespace

EdgeKernels::EdgeKernels(const Program& p)
    : p_(p),
      blur_rows_(p.program, "blur_rows"),
      blur_columns_(p.program, "blur_columns"),
      classify_(p.program, "classify"),
      boost_lines_(p.program, "boost_lines"),
      hysteresis_(p.program, "hysteresis_pass"),
      count_rows_(p.program, "count_row_edges"),
      list_edges_(p.program, "list_edges"),
      blur_strips_(p.pixels_per_item > 1 ? std::optional<Kernel>(std::in_place, p.program, "blur_strips")
                                         : std::nullopt) {}

void EdgeKernels::start(Queue& queue, DeviceMaps& maps, const cv::Mat1b& grey_in, const EdgePlan& plan, EdgeMap& out) {
  if (started_.out) {  // started and never finished (the caller threw in between): dropped
    queue.queue().finish();
    queue.settle();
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
  DeviceMap& map = maps.oldest();
  map.tag = 0;  // its old map is gone from here on
  started_.map = &map;
  // The one-pass blur reads its rows padded (kernels/edges.cl's blur_strips).
  // The non-blocking write reads the copy after this returns.
  const bool strips = one_pass_blur(plan);
  if (strips) {
    const int pad = Program::kMaxBlurRadius;
    const int last_strip = static_cast<int>(round_up(W, p_.pixels_per_item)) - W;
    // Isolated: a view's border is its own edge, not its parent's pixels.
    cv::copyMakeBorder(grey_in, grey_kept_, 0, 0, pad, pad + last_strip, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  } else {
    grey_in.copyTo(grey_kept_);
  }
  queue.write("write image", grey_.at_least(c, grey_kept_.total()), grey_kept_.total(), grey_kept_.data);
  blur(queue, plan, W, H, strips);
  queue.run_2d(classify_, W, H, b0_(), b1_(), W, H, plan.high_sq, plan.low_sq, plan.boost_floor_sq,
               level_.at_least(c, pixels), map.mask.at_least(c, pixels), crossings_.at_least(c, pixels));
  if (plan.line_boost) queue.run_2d(boost_lines_, W, H, b0_(), crossings_(), W, H, plan.high_sq, level_(), map.mask());
  hysteresis_round(queue, W, H, map, 0);
  list_edges(queue, W, H, map);
}

void EdgeKernels::finish(Queue& queue, DeviceMaps& maps, EdgeMap& out, bool pixels_on_device) {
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
  queue.read("read edge count and flag", status_(), sizeof status, &status, CL_TRUE);
  if (status.grew) {
    for (int pass = kPassesPerRound; status.grew; pass += kPassesPerRound) {
      hysteresis_round(queue, W, H, map, pass);
      queue.read("read edge count and flag", status_(), sizeof status, &status, CL_TRUE);
    }
    list_edges(queue, W, H, map);
    queue.read("read edge count and flag", status_(), sizeof status, &status, CL_TRUE);
  }
  const std::size_t n = static_cast<std::size_t>(status.edges), bytes = n * sizeof(EdgePixel);
  out.strong = status.strong;
  out.edges.resize(n);
  out.mask.create(H, W);
  out.index.create(H, W);
  // The map keeps an edge list of its own size; the list kernel's buffer holds a whole image's worth.
  if (bytes)
    queue.queue().enqueueCopyBuffer(edge_scratch_(), map.edges.at_least(c, bytes), 0, 0, bytes, nullptr,
                                    queue.event("copy edge list"));
  out.host_pixels = !pixels_on_device;
  if (pixels_on_device) {
    queue.read("read edge list", edge_scratch_(), bytes, out.edges.data(), CL_TRUE);
  } else {
    queue.read("read edge list", edge_scratch_(), bytes, out.edges.data());
    queue.read("read edge map", map.mask(), pixels, out.mask.data);
    queue.read("read edge index", map.index(), pixels * 4, out.index.data, CL_TRUE);
  }
  queue.settle();
  maps.keep(map, out);
}

// Both Gaussians fit blur_strips' ring (a CPU's kernels).
bool EdgeKernels::one_pass_blur(const EdgePlan& plan) const {
  return blur_strips_ &&
         static_cast<int>(std::max(plan.taps0.size(), plan.taps1.size())) / 2 <= Program::kMaxBlurRadius;
}
// The two Gaussians: their taps (written when they change), then one pass
// down strips of the padded image, or rows, then columns.
void EdgeKernels::blur(Queue& queue, const EdgePlan& plan, int W, int H, bool strips) {
  const cl::Context& c = p_.context;
  for (const auto& [taps, kept] : {std::pair{&plan.taps0, &taps0_}, std::pair{&plan.taps1, &taps1_}})
    if (kept->second != *taps) {
      kept->second = *taps;
      queue.write("write taps", kept->first.at_least(c, taps->size() * 4), taps->size() * 4, kept->second.data());
    }
  const int r0 = static_cast<int>(plan.taps0.size()) / 2, r1 = static_cast<int>(plan.taps1.size()) / 2;
  const std::size_t pixels = static_cast<std::size_t>(W) * H;
  if (strips) {
    queue.run_walks(*blur_strips_, (W + p_.pixels_per_item - 1) / p_.pixels_per_item, grey_(), grey_kept_.cols, W, H,
                    taps0_.first(), r0, taps1_.first(), r1, b0_.at_least(c, pixels * 2), b1_.at_least(c, pixels * 2));
    return;
  }
  queue.run_2d(blur_rows_, W, H, grey_(), W, H, taps0_.first(), r0, taps1_.first(), r1,
               rows_[0].at_least(c, pixels * 2), rows_[1].at_least(c, pixels * 2));
  queue.run_2d(blur_columns_, W, H, rows_[0](), rows_[1](), W, H, taps0_.first(), r0, taps1_.first(), r1,
               b0_.at_least(c, pixels * 2), b1_.at_least(c, pixels * 2));
}

// One round from pass `first`, from and into map.mask.
void EdgeKernels::hysteresis_round(Queue& queue, int W, int H, DeviceMap& map, int first) {
  const cl::Context& c = p_.context;
  cl::Buffer& status = status_.at_least(c, sizeof(EdgeStatus));
  const int tiles = ((W + p_.tile_w - 1) / p_.tile_w) * ((H + p_.tile_h - 1) / p_.tile_h);
  mask_scratch_.at_least(c, static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
  if (p_.serial_hysteresis) dirty_[0].at_least(c, tiles * 4), dirty_[1].at_least(c, tiles * 4);
  for (int pass = first; pass < first + kPassesPerRound; ++pass) {
    const bool last = pass == first + kPassesPerRound - 1;
    // From one buffer into the other, the enqueued kernel keeping its buffers through the swap.
    Queue::set_args(hysteresis_.kernel, 0, level_(), map.mask(), W, H, mask_scratch_(), status, pass == first ? 1 : 0,
                    last ? 1 : 0);
    if (p_.serial_hysteresis) {  // a work-group a tile, so that the cores share them out
      Queue::set_args(hysteresis_.kernel, 8, pass == 0 ? 1 : 0, dirty_[pass % 2](), dirty_[1 - pass % 2]());
      queue.queue().enqueueNDRangeKernel(hysteresis_.kernel, cl::NullRange, cl::NDRange(tiles), cl::NDRange(1), nullptr,
                                         queue.event(hysteresis_.name.c_str()));
    } else {
      queue.queue().enqueueNDRangeKernel(
          hysteresis_.kernel, cl::NullRange, cl::NDRange(round_up(W, p_.tile_w), round_up(H, p_.tile_h)),
          cl::NDRange(p_.tile_w, p_.tile_h), nullptr, queue.event(hysteresis_.name.c_str()));
    }
    std::swap(map.mask, mask_scratch_);
  }
}
// The edge counts a row, then the list in raster order, the index map and the bits.
void EdgeKernels::list_edges(Queue& queue, int W, int H, DeviceMap& map) {
  const cl::Context& c = p_.context;
  const std::size_t pixels = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  const std::size_t cells = static_cast<std::size_t>((W + 31) / 32) * static_cast<std::size_t>(H);
  queue.run_walks(count_rows_, H, map.mask(), level_(), W, H, row_edges_.at_least(c, H * 4),
                  row_strong_.at_least(c, H * 4));
  queue.run_walks(list_edges_, H, map.mask(), b0_(), b1_(), W, H, row_edges_(), row_strong_(),
                  static_cast<float>(1.0 / EdgePlan::kGradientScale), map.index.at_least(c, pixels * 4),
                  edge_scratch_.at_least(c, pixels * sizeof(EdgePixel)), map.bits.at_least(c, cells * 4),
                  map.before.at_least(c, cells * 4), status_.at_least(c, sizeof(EdgeStatus)));
}

}  // namespace thinobs::opencl
