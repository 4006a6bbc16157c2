// The test process's environment, set before any test runs: PoCL keeps the
// kernels it compiles inside the build tree (built once, not in the user's
// home), unless the caller named a cache of its own.
#include <cstdlib>
#include <filesystem>

namespace {

const bool kEnvironmentSet = [] {
  std::filesystem::create_directories(THINOBS_TEST_TMPDIR);
  setenv("POCL_CACHE_DIR", THINOBS_POCL_CACHE_DIR, 0);
  return true;
}();

}  // namespace
