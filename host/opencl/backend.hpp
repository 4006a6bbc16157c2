#pragma once
// The OpenCL backend: kernels/ run through the host glue, behind the Backend
// interface (make_backend("opencl") in host/backend.hpp).
#include <memory>
#include <string>
#include <vector>

#include "host/backend.hpp"
#include "host/opencl/program.hpp"

namespace thinobs {

// On the device a spec names (host/opencl/device.hpp: "P:D", a part of its
// name, empty for $THINOBS_OPENCL_DEVICE or the first GPU). Throws
// std::runtime_error when there is no such device or the kernels do not build.
// With THINOBS_OPENCL_PROFILE=1 in the environment its queue records every
// command's device time (opencl_device_times).
// shape: how the kernels are shaped (host/opencl/program.hpp), by default as the device type prefers.
std::unique_ptr<Backend> make_opencl_backend(const std::string& device_spec,
                                             opencl::KernelShape shape = opencl::KernelShape::automatic);

constexpr const char* kProfileVariable = "THINOBS_OPENCL_PROFILE";

// Device time of each kernel and each transfer, summed since the backend was
// made: empty unless it is an OpenCL backend made with profiling on.
struct DeviceTime {
  std::string what;  // a kernel's name, or "write ..." / "read ..." for a transfer
  long commands = 0;
  double ms = 0;
};
std::vector<DeviceTime> opencl_device_times(const Backend& backend);

}  // namespace thinobs
