#include "kernels/distance.hpp"

#include <algorithm>

namespace thinobs::opencl {

DistanceKernels::DistanceKernels(const Program& p)
    : p_(p), distance_columns_(p.program, "distance_columns"), distance_rows_(p.program, "distance_rows") {}

void DistanceKernels::run(Queue& queue, DeviceMaps& maps, const EdgeMap& edges, const DistanceParams& params,
                          DistanceField& out) {
  const int W = edges.mask.cols, H = edges.mask.rows;
  const std::size_t pixels = edges.mask.total();
  const cl::Context& c = queue.context();
  const int R = std::max(0, params.max_px);
  out.squared.create(H, W);
  out.nearest.create(H, W);
  if (pixels == 0) return;
  DeviceMap& map = maps.on_device(edges, queue);
  const int column_items = (W + p_.pixels_per_item - 1) / p_.pixels_per_item;
  // The columns' rows padded by a vector each side (kernels/distance.cl), a whole number of vectors.
  const int pitch = static_cast<int>(round_up(W, p_.pixels_per_item)) + 2 * p_.pixels_per_item;
  const std::size_t padded = static_cast<std::size_t>(pitch) * H;
  queue.run_walks(distance_columns_, column_items, map.mask(), map.index(), W, H, R * R, pitch,
                  col_sq_.at_least(c, padded * 4), col_row_.at_least(c, pixels * 4), col_edge_.at_least(c, padded * 4));
  queue.run_2d(distance_rows_, W, H, col_sq_(), col_edge_(), W, H, R, pitch, squared_.at_least(c, pixels * 4),
               nearest_.at_least(c, pixels * 4));
  queue.read("read distances", squared_(), pixels * 4, out.squared.data);
  queue.read("read nearest edges", nearest_(), pixels * 4, out.nearest.data, CL_TRUE);
  queue.settle();
}

}  // namespace thinobs::opencl
