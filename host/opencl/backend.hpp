#pragma once
// The OpenCL backend: kernels/ run through the host glue, behind the Backend
// interface (make_backend("opencl") in host/backend.hpp).
#include <memory>
#include <string>

#include "host/backend.hpp"

namespace thinobs {

// On the device a spec names (host/opencl/device.hpp: "P:D", a part of its
// name, empty for $THINOBS_OPENCL_DEVICE or the first GPU). Throws
// std::runtime_error when there is no such device or the kernels do not build.
std::unique_ptr<Backend> make_opencl_backend(const std::string& device_spec);

}  // namespace thinobs
