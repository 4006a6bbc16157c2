#pragma once
// The simd backends: simd/ built for each instruction set of the build
// (cmake/SimdTargets.cmake), the one to run chosen when a backend is made,
// from what this CPU has. Every one gives the reference's bits.
#include <memory>
#include <string>
#include <vector>

#include "stages/backend.hpp"

namespace thinobs {

// The instruction sets built in that this CPU runs, widest first
// ("avx512", "avx2", then "baseline": the compiler's default for the target).
std::vector<std::string> simd_instruction_sets();

// The backend of the instruction set named, or of the first of
// simd_instruction_sets() when none is. Throws std::invalid_argument for one
// that is not built in or that this CPU lacks.
std::unique_ptr<Backend> make_simd_backend(const std::string& instruction_set = "");

}  // namespace thinobs
