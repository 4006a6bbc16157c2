#pragma once
// What every fuzz target shares: the readers take files, so each input is
// written to one scratch file first; a reader may refuse it only with an
// InputError (naming the file). Any other exception is a finding: a message
// from yaml-cpp or OpenCV alone would name no file, and a bad_alloc means an
// allocation not bounded by the input.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "host/report.hpp"

namespace thinobs::fuzz {

inline std::filesystem::path scratch_file(const char* extension) {
  const char* dir = std::getenv("TMPDIR");
  return std::filesystem::path(dir && *dir ? dir : "/tmp") /
         ("thinobs_fuzz_" + std::to_string(getpid()) + extension);
}

template <class Read>
int read_as_file(const std::uint8_t* data, std::size_t size, const char* extension, Read read) {
  const std::filesystem::path file = scratch_file(extension);
  {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    read(file);
  } catch (const InputError&) {
    // refused, with the file named: what a bad input should get
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: not an InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}

}  // namespace thinobs::fuzz
