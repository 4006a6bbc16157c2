#pragma once
// The host glue of kernels/edges.cl: the blurs, the classification, the
// hysteresis in rounds and the edge list, enqueued without waiting, then read
// back into the host's EdgeMap; the map stays on the device (DeviceMaps).
#include <optional>
#include <utility>
#include <vector>

#include "kernels/buffers.hpp"

namespace thinobs::opencl {

class EdgeKernels {
 public:
  explicit EdgeKernels(const Program& p);
  // Everything enqueued without waiting: the blurs, the classification, a
  // first round of hysteresis passes, the edges listed as if it sufficed.
  void start(Queue& queue, DeviceMaps& maps, const cv::Mat1b& grey, const EdgePlan& plan, EdgeMap& out);
  // Rounds of passes until the last pass of one adds nothing (listing the
  // edges again after them), then the reads; with pixels_on_device the list only.
  void finish(Queue& queue, DeviceMaps& maps, EdgeMap& out, bool pixels_on_device);

 private:
  // Both Gaussians fit blur_strips' ring (a CPU's kernels).
  bool one_pass_blur(const EdgePlan& plan) const;
  void blur(Queue& queue, const EdgePlan& plan, int W, int H, bool strips);
  void hysteresis_round(Queue& queue, int W, int H, DeviceMap& map, int first);
  void list_edges(Queue& queue, int W, int H, DeviceMap& map);

  const Program& p_;
  Kernel blur_rows_, blur_columns_, classify_, boost_lines_, hysteresis_, count_rows_, list_edges_;
  std::optional<Kernel> blur_strips_;  // the CPU shape's one-pass blur (pixels_per_item > 1)
  Buffer grey_, rows_[2], b0_, b1_, level_, mask_scratch_, dirty_[2], status_, row_edges_, row_strong_, edge_scratch_,
      crossings_;
  std::pair<Buffer, std::vector<int>> taps0_, taps1_;
  cv::Mat1b grey_kept_;
  // The view whose edges were started and are not finished.
  struct Started {
    DeviceMap* map = nullptr;
    int W = 0, H = 0;
    const EdgeMap* out = nullptr;
  } started_;
};

}  // namespace thinobs::opencl
