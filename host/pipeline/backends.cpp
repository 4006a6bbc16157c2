#include "host/pipeline/backends.hpp"

#include <stdexcept>

#include "host/build_config.hpp"
#include "kernels/backend.hpp"
#include "ref/backend.hpp"
#include "simd/backend.hpp"

namespace thinobs {

bool opencl_built_in() { return THINOBS_WITH_OPENCL; }

std::unique_ptr<Backend> make_named_backend(const std::string& name, const std::string& opencl_device) {
  if (name == "simd") return make_simd_backend();
  if (name.rfind("simd:", 0) == 0) return make_simd_backend(name.substr(5));
  if (name == "ref") return make_ref_backend();
  if (name == "opencl") {
#if THINOBS_WITH_OPENCL
    return make_opencl_backend(opencl_device);
#else
    (void)opencl_device;
    throw std::runtime_error("this thinobs is built without OpenCL (THINOBS_WITH_OPENCL=OFF)");
#endif
  }
  throw std::invalid_argument("unknown backend '" + name + "' (available: simd, simd:ISA, ref, opencl)");
}

std::unique_ptr<Backend> make_backend(const std::string& name, const std::string& opencl_device,
                                      const Reporter& report) {
  if (name != "opencl") return make_named_backend(name, opencl_device);
  try {
    return make_named_backend(name, opencl_device);
  } catch (const std::exception& e) {
    report.warning(std::string("the OpenCL backend is not available, running on simd instead: ") + e.what());
    return make_simd_backend();
  }
}

std::vector<std::string> backends_here() {
  std::vector<std::string> names{"ref"};
  for (const std::string& isa : simd_instruction_sets()) names.push_back("simd:" + isa);
  if (THINOBS_WITH_OPENCL) names.emplace_back("opencl");
  return names;
}

}  // namespace thinobs
