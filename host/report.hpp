#pragma once
// Errors about bad input. The message always names the file, and the line or
// frame where there is one, so that a user can find and mend it.
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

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

// Where the library's messages go (a skipped frame, timestamps out of
// order, a backend that fell back): the library never prints. A Reporter
// made from nothing drops them; the command line's prints them to stderr
// (tools/console.hpp), a robot's sends them to its log.
enum class Severity { info, warning };

class Reporter {
 public:
  using Sink = std::function<void(Severity, const std::string&)>;
  Reporter() = default;
  // Any callable with Sink's signature (a lambda, a Sink) is a Reporter.
  template <class F, class = std::enable_if_t<std::is_invocable_v<F&, Severity, const std::string&>>>
  Reporter(F sink) : sink_(std::move(sink)) {}  // NOLINT(google-explicit-constructor)
  void info(const std::string& message) const { send(Severity::info, message); }
  void warning(const std::string& message) const { send(Severity::warning, message); }

 private:
  void send(Severity severity, const std::string& message) const {
    if (sink_) sink_(severity, message);
  }
  Sink sink_;
};

}  // namespace thinobs
