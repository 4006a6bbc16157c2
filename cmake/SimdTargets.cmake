# The instruction sets simd/ is compiled for, besides the target's baseline.
#
# The library is compiled for the baseline of its target (x86-64: SSE2;
# AArch64: NEON), so that one binary runs on any CPU of it and a program
# built without -m flags sees the headers as the library did. simd/ alone is
# compiled once more for each set listed here, each copy in a namespace of
# its own (simd/isa.hpp); make_simd_backend picks the widest one the CPU has
# at run time (simd/dispatch.cpp). Their flags stay on those copies.
#
#   THINOBS_SIMD_TARGETS   x86-64 default "avx2;avx512" (those the compiler
#                          takes); elsewhere none. Empty: the baseline only.
include(CheckCXXCompilerFlag)

set(_thinobs_flags_avx2 -mavx2 -mfma -mbmi2)
set(_thinobs_flags_avx512 -mavx512f -mavx512cd -mavx512dq -mavx512bw -mavx512vl -mavx2 -mfma -mbmi2)

if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(_default_targets "")
  foreach(isa avx2 avx512)
    string(REPLACE ";" " " joined "${_thinobs_flags_${isa}}")
    set(CMAKE_REQUIRED_QUIET TRUE)
    check_cxx_compiler_flag("${joined}" THINOBS_CXX_HAS_${isa})
    if(THINOBS_CXX_HAS_${isa})
      list(APPEND _default_targets ${isa})
    endif()
  endforeach()
else()
  set(_default_targets "")
endif()
set(THINOBS_SIMD_TARGETS "${_default_targets}" CACHE STRING
    "Instruction sets simd/ is compiled for besides the baseline, chosen at run time (x86-64: avx2, avx512)")
foreach(isa IN LISTS THINOBS_SIMD_TARGETS)
  if(NOT DEFINED _thinobs_flags_${isa})
    message(FATAL_ERROR "THINOBS_SIMD_TARGETS: '${isa}' is not one of avx2, avx512")
  endif()
endforeach()
message(STATUS "thinobs simd backend: baseline + [${THINOBS_SIMD_TARGETS}], chosen at run time")

# A copy of `sources` for each of THINOBS_SIMD_TARGETS, compiled into `target`.
function(thinobs_add_simd_copies target)
  foreach(isa IN LISTS THINOBS_SIMD_TARGETS)
    set(copy ${target}_simd_${isa})
    add_library(${copy} OBJECT ${ARGN})
    set_target_properties(${copy} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${copy} PRIVATE ${_thinobs_flags_${isa}})
    target_compile_definitions(${copy} PRIVATE THINOBS_SIMD_ISA=${isa}
                               $<TARGET_PROPERTY:${target},COMPILE_DEFINITIONS>)
    target_include_directories(${copy} PRIVATE $<TARGET_PROPERTY:${target},INCLUDE_DIRECTORIES>)
    target_include_directories(${copy} SYSTEM PRIVATE ${xsimd_INCLUDE_DIRS})
    target_link_libraries(${copy} PRIVATE opencv_core $<$<TARGET_EXISTS:OpenMP::OpenMP_CXX>:OpenMP::OpenMP_CXX>)
    thinobs_warnings(${copy})
    if(isa STREQUAL "avx512" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      # GCC 12 warns inside its own AVX-512 intrinsics headers (__Y "may be
      # used uninitialized", from _mm512_undefined_*).
      target_compile_options(${copy} PRIVATE -Wno-maybe-uninitialized)
    endif()
    string(TOUPPER ${isa} ISA)
    target_compile_definitions(${target} PRIVATE THINOBS_SIMD_BUILT_${ISA})
    # After the library's own objects: where a copy and the baseline define
    # the same inline function, the linker keeps the baseline's.
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:${copy}>)
  endforeach()
endfunction()
