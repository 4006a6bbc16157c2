#include "host/error.hpp"

#include <iostream>

namespace thinobs {

Reporter stderr_reporter() {
  return [](const std::string& message) { std::cerr << "thinobs: " << message << "\n"; };
}

}  // namespace thinobs
