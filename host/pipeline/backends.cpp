#include "host/pipeline/backends.hpp"

#include <stdexcept>

#include "host/build_config.hpp"
#include "kernels/backend.hpp"
#include "ref/backend.hpp"
#include "simd/backend.hpp"

namespace thinobs {

bool opencl_built_in() { return THINOBS_WITH_OPENCL; }

std::unique_ptr<Backend> make_backend(const std::string& name, const std::string& opencl_device,
                                      const Reporter& report) {
  if (name == "simd") return make_simd_backend();
  if (name == "ref") return make_ref_backend();
  if (name == "opencl") {
#if THINOBS_WITH_OPENCL
    try {
      return make_opencl_backend(opencl_device);
    } catch (const std::exception& e) {
      report.warning(std::string("the OpenCL backend is not available, running on simd instead: ") + e.what());
      return make_simd_backend();
    }
#else
    (void)opencl_device;
    report.warning("this thinobs is built without OpenCL (THINOBS_WITH_OPENCL=OFF), running on simd instead");
    return make_simd_backend();
#endif
  }
  throw std::invalid_argument("unknown backend '" + name + "' (available: simd, ref, opencl)");
}

}  // namespace thinobs
