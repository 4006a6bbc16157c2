#pragma once
// A progress line for long runs: redrawn in place on a terminal, a line per
// tenth of the work when stderr goes to a file.
#include <cstdio>
#include <functional>
#include <string>
#include <unistd.h>

namespace thinobs::cli {

inline std::function<void(int, int)> progress_line(const std::string& label) {
  const bool tty = isatty(fileno(stderr));
  return [label, tty, last = -1](int done, int total) mutable {
    const int tenth = total > 0 ? 10 * done / total : 0;
    if (tty) std::fprintf(stderr, "\r%s %d/%d%s", label.c_str(), done, total, done == total ? "\n" : "");
    else if (tenth != last) std::fprintf(stderr, "%s %d/%d\n", label.c_str(), done, total);
    last = tenth;
  };
}

}  // namespace thinobs::cli
