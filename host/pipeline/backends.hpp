#pragma once
// The backends by name, for the detector and the command line.
#include <memory>
#include <string>
#include <vector>

#include "host/report.hpp"
#include "stages/backend.hpp"

namespace thinobs {

// The names make_backend takes.
constexpr const char* kBackendNames[] = {"simd", "ref", "opencl"};

// "simd" (the default on a CPU), "ref" or "opencl" on the device that
// opencl_device names (kernels/device.hpp). When there is no OpenCL device,
// the kernels do not build or the library was built without OpenCL,
// "opencl" reports why (a warning) and gives "simd": a robot keeps its
// obstacle detection. Throws std::invalid_argument for an unknown name.
std::unique_ptr<Backend> make_backend(const std::string& name, const std::string& opencl_device = "",
                                      const Reporter& report = {});

// Whether this build of the library has the OpenCL backend (THINOBS_WITH_OPENCL).
bool opencl_built_in();

}  // namespace thinobs
