# THINOBS_SANITIZE: AddressSanitizer and UndefinedBehaviorSanitizer over all
# of the project's code (tools/scripts/setup.sh test builds the suite a second time
# so, with clang, in build-sanitize/). THINOBS_FUZZ: libFuzzer targets of the
# readers (tests/fuzz/), which need clang; every other target is built with
# coverage for them too.
option(THINOBS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(THINOBS_FUZZ "Build the libFuzzer targets of the readers (clang)" OFF)

if(THINOBS_SANITIZE)
  # Undefined behaviour stops the test that meets it instead of printing and going on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(THINOBS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "THINOBS_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
