#pragma once
// simd/ is compiled once for each instruction set the build targets
// (cmake/SimdTargets.cmake), each copy in an inline namespace of its own
// named by THINOBS_SIMD_ISA, so that the copies live side by side in one
// library and make_simd_backend (simd/backend.hpp) picks one at run time.
// A file compiled without it (the baseline instruction set) gets `baseline`.
#ifndef THINOBS_SIMD_ISA
#define THINOBS_SIMD_ISA baseline
#endif
