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

// make_named_backend, except that "opencl" falls back: when there is no
// OpenCL device, the kernels do not build or the library was built without
// OpenCL, it reports why (a warning) and gives "simd", so that a robot keeps
// its obstacle detection. opencl_device: kernels/device.hpp.
std::unique_ptr<Backend> make_backend(const std::string& name, const std::string& opencl_device = "",
                                      const Reporter& report = {});

// The backend named, never a fallback: "simd" (the widest copy this CPU
// runs), "simd:ISA" (that copy, simd/backend.hpp), "ref" or "opencl".
// Throws what stopped it: std::invalid_argument for an unknown name or a
// copy that is not built or not run here, std::runtime_error for OpenCL.
std::unique_ptr<Backend> make_named_backend(const std::string& name, const std::string& opencl_device = "");

// Every backend this build and this CPU can make, by make_named_backend's
// names: ref, each simd copy (widest first), opencl when built in.
std::vector<std::string> backends_here();

// Whether this build of the library has the OpenCL backend (THINOBS_WITH_OPENCL).
bool opencl_built_in();

}  // namespace thinobs
