#include "host/backend.hpp"

#include <iostream>
#include <stdexcept>

#include "host/opencl/backend.hpp"

namespace thinobs {

std::unique_ptr<Backend> make_backend(const std::string& name, const std::string& opencl_device) {
  if (name == "simd") return make_simd_backend();
  if (name == "ref") return make_ref_backend();
  if (name == "opencl") {
    try {
      return make_opencl_backend(opencl_device);
    } catch (const std::exception& e) {
      std::cerr << "thinobs: the OpenCL backend is not available, running on simd instead: " << e.what() << "\n";
      return make_simd_backend();
    }
  }
  throw std::invalid_argument("unknown backend '" + name + "' (available: simd, ref, opencl)");
}

}  // namespace thinobs
