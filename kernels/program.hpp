#pragma once
// The kernels of kernels/, built for one device once per process: the build
// options chosen from the device's properties, the build log in the error
// when the build fails.
#include <string>

#include "kernels/backend.hpp"
#include "kernels/device.hpp"

namespace thinobs::opencl {

// The OpenCL C of kernels/ with stages/formulas.h in front, embedded at
// build time (the generated kernel_source.cpp).
const char* kernel_source();


struct Program {
  DeviceInfo device;
  bool serial_hysteresis = false;
  cl::Context context;
  cl::Program program;
  std::string options;  // the build options it was built with
  int rounding_ulps = 0;                 // $THINOBS_OPENCL_ROUNDING_ULPS (stages/formulas.h's ROUNDING_ULPS)
  int tile_w = 1, tile_h = 1;            // hysteresis tiles (a work-item or a work-group each)
  int pixels_per_item = 1;               // of a row, a vector of them, in the per-pixel kernels
  std::size_t local_x = 1, local_y = 1;  // work-group of the per-pixel kernels
  // Of the kernels whose work-items each walk a row, a column or a segment:
  // 1 on a CPU (a work-group a walk: the cores share them out, and no lanes
  // run across walks of different lengths), 64 on a GPU (or what it allows).
  std::size_t local_walk = 1;
  // Both blurs in one pass down strips of pixels_per_item columns (a CPU's
  // shape) while the Gaussians' radii fit this: edges.cl's ring of rows.
  static constexpr int kMaxBlurRadius = 8;
};

// The -D options of a program's shape (its tiles, pixels a work-item, blur
// radius) and the rounding flag its device allows: what it is built with,
// and what tests/test_kernel_targets.cpp compiles the kernels for GPUs with.
std::string build_options(const Program& p);

// Builds OpenCL C for a device; throws std::runtime_error with the device's
// build log when it does not build.
cl::Program build_source(const cl::Context& context, const DeviceInfo& device, const std::string& source,
                         const std::string& options);

// Builds on first use for a device and keeps it for the process (thread-safe).
// Throws std::runtime_error with the device's build log when the build fails.
const Program& program_for(const DeviceInfo& device, KernelShape shape = KernelShape::automatic);

}  // namespace thinobs::opencl
