#include "host/backend.hpp"

#include <stdexcept>

namespace thinobs {

std::unique_ptr<Backend> make_backend(const std::string& name) {
  if (name == "simd") return make_simd_backend();
  if (name == "ref") return make_ref_backend();
  throw std::invalid_argument("unknown backend '" + name + "' (available: simd, ref)");
}

}  // namespace thinobs
