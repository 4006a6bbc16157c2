#pragma once
// The host glue of kernels/distance.cl: the columns' pass, then the rows',
// over a map on the device, the field read back.
#include "kernels/buffers.hpp"

namespace thinobs::opencl {

class DistanceKernels {
 public:
  explicit DistanceKernels(const Program& p);
  void run(Queue& queue, DeviceMaps& maps, const EdgeMap& edges, const DistanceParams& params, DistanceField& out);

 private:
  const Program& p_;
  Kernel distance_columns_, distance_rows_;
  Buffer col_sq_, col_row_, col_edge_, squared_, nearest_;
};

}  // namespace thinobs::opencl
