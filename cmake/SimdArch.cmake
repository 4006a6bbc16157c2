# The instruction set of the simd/ backend, chosen at configure time.
#
#   THINOBS_SIMD_ARCH=auto     (default) the widest of AVX-512, AVX2 and SSE2
#                              that both the compiler and this machine's CPU have
#   THINOBS_SIMD_ARCH=avx512 | avx2 | sse2 | native
#                              that set, whatever this CPU has (a robot's CPU)
#   THINOBS_SIMD_ARCH=custom   the flags in THINOBS_SIMD_FLAGS, e.g.
#                              "-march=armv8-a" for NEON, "-mcpu=cortex-a72"
#
# The flags apply to the whole project, not only to simd/: inline functions of
# shared headers (OpenCV's, the stages') must be compiled one way, or the
# linker may keep an AVX-512 copy for code that was meant to run anywhere.
# xsimd then picks the best instruction set the flags enable.
include(CheckCXXCompilerFlag)

set(THINOBS_SIMD_ARCH "auto" CACHE STRING "Instruction set of the simd backend: auto, avx512, avx2, sse2, native, custom")
set_property(CACHE THINOBS_SIMD_ARCH PROPERTY STRINGS auto avx512 avx2 sse2 native custom)
set(THINOBS_SIMD_FLAGS "" CACHE STRING "Compiler flags for THINOBS_SIMD_ARCH=custom")

set(_avx512_flags -mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl -mavx2 -mfma -mbmi2)
set(_avx2_flags -mavx2 -mfma -mbmi2)
set(_sse2_flags -msse2)

function(_thinobs_cpu_has flag out)
  set(has FALSE)
  if(EXISTS /proc/cpuinfo)
    file(STRINGS /proc/cpuinfo lines REGEX "^flags")
    list(GET lines 0 first)
    string(REGEX MATCH " ${flag}( |$)" found " ${first}")
    if(found)
      set(has TRUE)
    endif()
  endif()
  set(${out} ${has} PARENT_SCOPE)
endfunction()

function(_thinobs_compiler_has name flags out)
  string(REPLACE ";" " " joined "${flags}")
  set(CMAKE_REQUIRED_QUIET TRUE)
  check_cxx_compiler_flag("${joined}" ${name})
  set(${out} ${${name}} PARENT_SCOPE)
endfunction()

set(_arch ${THINOBS_SIMD_ARCH})
if(_arch STREQUAL "auto")
  set(_arch "")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    _thinobs_cpu_has(avx512bw _cpu512)
    _thinobs_cpu_has(avx512vl _cpu512vl)
    _thinobs_compiler_has(THINOBS_CXX_AVX512 "${_avx512_flags}" _cc512)
    _thinobs_cpu_has(avx2 _cpu2)
    _thinobs_cpu_has(fma _cpufma)
    _thinobs_compiler_has(THINOBS_CXX_AVX2 "${_avx2_flags}" _cc2)
    if(_cpu512 AND _cpu512vl AND _cc512)
      set(_arch avx512)
    elseif(_cpu2 AND _cpufma AND _cc2)
      set(_arch avx2)
    else()
      set(_arch sse2)
    endif()
  endif()
endif()

if(_arch STREQUAL "avx512")
  set(_flags ${_avx512_flags})
elseif(_arch STREQUAL "avx2")
  set(_flags ${_avx2_flags})
elseif(_arch STREQUAL "sse2")
  set(_flags ${_sse2_flags})
elseif(_arch STREQUAL "native")
  set(_flags -march=native)
elseif(_arch STREQUAL "custom")
  separate_arguments(_flags UNIX_COMMAND "${THINOBS_SIMD_FLAGS}")
elseif(_arch STREQUAL "")
  set(_flags "")  # not x86: the compiler's default (AArch64 has NEON by default)
  set(_arch "compiler default")
else()
  message(FATAL_ERROR "THINOBS_SIMD_ARCH=${THINOBS_SIMD_ARCH}: expected auto, avx512, avx2, sse2, native or custom")
endif()
message(STATUS "thinobs simd backend: ${_arch} (${_flags})")
set(THINOBS_SIMD_DESCRIPTION "${_arch}")
add_compile_options(${_flags})
if(_arch STREQUAL "avx512" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 warns inside its own AVX-512 intrinsics headers (__Y "may be used
  # uninitialized", from _mm512_undefined_*): noise in every file that uses Eigen.
  add_compile_options(-Wno-maybe-uninitialized)
endif()
