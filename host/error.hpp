#pragma once
// Errors about bad input. The message always names the file, and the line or
// frame where there is one, so that a user can find and mend it.
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace thinobs {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}

  // "FILE:LINE: what" (LINE omitted when 0), the form compilers use.
  static InputError at(const std::filesystem::path& file, int line, const std::string& what) {
    std::string where = file.string();
    if (line > 0) where += ":" + std::to_string(line);
    return InputError(where + ": " + what);
  }
};

// Where recoverable problems go (a skipped frame, timestamps out of order).
// The default prints to stderr; tests and the API collect them.
using Reporter = std::function<void(const std::string&)>;
Reporter stderr_reporter();

}  // namespace thinobs
