#pragma once
// The stages' threads: OpenMP's when the library is built with it
// (THINOBS_WITH_OPENMP), else the caller's one; the `#pragma omp` loops then
// run serially, with the same results (each item is computed alone).
#ifdef _OPENMP
#include <omp.h>
#endif

namespace thinobs {

inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

inline int team_size() {  // the threads of the parallel region it is called in
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

inline int thread_number() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

}  // namespace thinobs
