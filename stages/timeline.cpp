#include "stages/timeline.hpp"

#include <atomic>
#include <mutex>

namespace thinobs::timeline {

namespace {

std::atomic<bool> on{false};
std::mutex mutex;
std::vector<Span>& spans() {
  static std::vector<Span> s;
  return s;
}

}  // namespace

void start() {
  const std::lock_guard<std::mutex> lock(mutex);
  spans().clear();
  on = true;
}

std::vector<Span> stop() {
  const std::lock_guard<std::mutex> lock(mutex);
  on = false;
  std::vector<Span> recorded;
  recorded.swap(spans());
  return recorded;
}

bool recording() { return on.load(std::memory_order_relaxed); }

void record(const char* lane, const char* what, Clock::time_point begin, Clock::time_point end) {
  if (!recording()) return;
  const std::lock_guard<std::mutex> lock(mutex);
  spans().push_back({lane, what, begin, end});
}

}  // namespace thinobs::timeline
