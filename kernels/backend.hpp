#pragma once
// The OpenCL backend: kernels/ run through their host glue (kernels/*.cpp),
// behind the Backend interface. Built when THINOBS_WITH_OPENCL is
// (host/build_config.hpp); this header needs no OpenCL headers.
#include <memory>
#include <string>
#include <vector>

#include "stages/backend.hpp"

namespace thinobs {

namespace opencl {

// How the kernels are shaped for a device (all give the same results):
//   cpu: a vector of twice the device's native int width of pixels a
//        work-item, at most 16 (PIXELS_PER_ITEM), hysteresis by a work-item a
//        tile flooding it alone (HYSTERESIS_SERIAL);
//   cpu_narrow: the same with vectors half as wide, what a CPU of half the
//        lanes gets (8 here: a 4-lane NEON core's), so that the tests run
//        that width where CI runs;
//   gpu: a pixel a work-item, hysteresis by a work-group a tile;
//   automatic: cpu on a CPU device, gpu on any other.
enum class KernelShape { automatic, cpu, cpu_narrow, gpu };

}  // namespace opencl

// The environment variable that names a device when --device does not.
constexpr const char* kDeviceVariable = "THINOBS_OPENCL_DEVICE";

// One line per OpenCL device of this machine (`thinobs devices`); empty when
// there is no OpenCL (no ICD).
std::vector<std::string> describe_opencl_devices();

// On the device a spec names (kernels/device.hpp: "P:D", a part of its
// name, empty for $THINOBS_OPENCL_DEVICE or the first GPU). Throws
// std::runtime_error when there is no such device or the kernels do not build.
// With THINOBS_OPENCL_PROFILE=1 in the environment its queue records every
// command's device time (opencl_device_times).
// shape: how the kernels are shaped (kernels/program.hpp), by default as the device type prefers.
std::unique_ptr<Backend> make_opencl_backend(const std::string& device_spec,
                                             opencl::KernelShape shape = opencl::KernelShape::automatic);

constexpr const char* kProfileVariable = "THINOBS_OPENCL_PROFILE";

// The most work-items a work-group of the gpu shape gets, when set (a whole
// number, at least 1): the device's maximum or 128, whichever is less, by default.
constexpr const char* kWorkGroupVariable = "THINOBS_OPENCL_WORK_GROUP";

// For the rounding test only: N > 0 builds the kernels as for a device that
// rounds division and square root N ulp off and flushes denormals
// (stages/formulas.h's ROUNDING_ULPS), so that they divide in integers
// (SOFT_DIVIDE_SQRT) as on such a device: tests/test_opencl_rounding.cpp.
constexpr const char* kRoundingVariable = "THINOBS_OPENCL_ROUNDING_ULPS";

// Device time of each kernel and each transfer, summed since the backend was
// made: empty unless it is an OpenCL backend made with profiling on.
struct DeviceTime {
  std::string what;  // a kernel's name, or "write ..." / "read ..." for a transfer
  long commands = 0;
  double ms = 0;
};
std::vector<DeviceTime> opencl_device_times(const Backend& backend);

}  // namespace thinobs
