#pragma once
// The command line's sink for the library's messages: stderr, one line each.
#include <iostream>

#include "host/report.hpp"

namespace thinobs {

inline Reporter stderr_reporter() {
  return Reporter([](Severity, const std::string& message) { std::cerr << "thinobs: " << message << "\n"; });
}

}  // namespace thinobs
