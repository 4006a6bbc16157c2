#pragma once
// The reference backend: the stages of ref/, the meaning of each, for reading and testing.
#include <memory>

#include "stages/backend.hpp"

namespace thinobs {

std::unique_ptr<Backend> make_ref_backend();

}  // namespace thinobs
