# A program that links an installed thinobs: configure with
#   cmake -S examples/minimal -B build-minimal -DCMAKE_PREFIX_PATH=PREFIX
# with the compiler's default flags; nothing else is needed.
cmake_minimum_required(VERSION 3.16)
project(thinobs_minimal LANGUAGES CXX)

find_package(thinobs CONFIG REQUIRED)

add_executable(thinobs_minimal main.cpp)
target_compile_features(thinobs_minimal PRIVATE cxx_std_17)
target_link_libraries(thinobs_minimal PRIVATE thinobs::thinobs)
