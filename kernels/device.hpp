#pragma once
// OpenCL devices: what this machine offers, and the one a user asks for.
#include <string>
#include <vector>

#include "kernels/backend.hpp"
#include "kernels/cl.hpp"

namespace thinobs::opencl {

struct DeviceInfo {
  int platform = 0, index = 0;  // the "P:D" a user names it by
  std::string platform_name, name, type, version;
  int compute_units = 0;
  std::size_t max_work_group = 1;
  std::size_t max_item_sizes[2] = {1, 1};
  std::size_t local_memory = 0;
  int native_int_width = 1;        // CL_DEVICE_NATIVE_VECTOR_WIDTH_INT: int lanes of its vector unit
  bool correctly_rounded = false;  // CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT: bit-equal to the reference
  cl::Device device;
};

// Every device of every platform; empty when there is no OpenCL (no ICD).
std::vector<DeviceInfo> list_devices();

// One line per device, for `thinobs devices`.
std::string describe(const DeviceInfo& d);

// spec: "P:D" (platform and device numbers of `thinobs devices`), "P", or a
// part of the platform or device name or type ("pocl", "nvidia", "gpu"),
// case-insensitive. Empty: $THINOBS_OPENCL_DEVICE, and when that is empty too
// the first GPU, else the first device. Throws std::runtime_error saying what
// exists when nothing matches.
DeviceInfo choose_device(const std::string& spec);

}  // namespace thinobs::opencl
