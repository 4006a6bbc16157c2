// The choice among the instruction sets simd/ was built for (THINOBS_SIMD_BUILT:
// avx512, avx2; the baseline copy always), by what this CPU reports. Compiled
// for the baseline instruction set like the rest of the library.
#include <stdexcept>

#include "simd/backend.hpp"

namespace thinobs {

namespace simd::baseline {
std::unique_ptr<Backend> make_backend();
}
#ifdef THINOBS_SIMD_BUILT_AVX2
namespace simd::avx2 {
std::unique_ptr<Backend> make_backend();
}
#endif
#ifdef THINOBS_SIMD_BUILT_AVX512
namespace simd::avx512 {
std::unique_ptr<Backend> make_backend();
}
#endif

namespace {

struct InstructionSet {
  const char* name;
  bool cpu_has;
  std::unique_ptr<Backend> (*make)();
};

// The flags each copy was compiled with (cmake/SimdTargets.cmake), all of them.
std::vector<InstructionSet> built_in() {
  std::vector<InstructionSet> sets;
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
#endif
#ifdef THINOBS_SIMD_BUILT_AVX512
  sets.push_back({"avx512",
                  __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
                      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
                      __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx2") &&
                      __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2"),
                  &simd::avx512::make_backend});
#endif
#ifdef THINOBS_SIMD_BUILT_AVX2
  sets.push_back({"avx2",
                  __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2"),
                  &simd::avx2::make_backend});
#endif
  sets.push_back({"baseline", true, &simd::baseline::make_backend});
  return sets;
}

}  // namespace

std::vector<std::string> simd_instruction_sets() {
  std::vector<std::string> names;
  for (const InstructionSet& s : built_in())
    if (s.cpu_has) names.emplace_back(s.name);
  return names;
}

std::unique_ptr<Backend> make_simd_backend(const std::string& instruction_set) {
  std::string built;
  for (const InstructionSet& s : built_in()) {
    if (!instruction_set.empty() && instruction_set != s.name) {
      built += std::string(built.empty() ? "" : ", ") + s.name;
      continue;
    }
    if (s.cpu_has) return s.make();
    if (!instruction_set.empty())
      throw std::invalid_argument("simd backend '" + instruction_set + "': this CPU does not have it");
  }
  throw std::invalid_argument("simd backend '" + instruction_set + "' is not built in (built: " + built + ")");
}

}  // namespace thinobs
