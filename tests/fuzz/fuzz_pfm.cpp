// The PFM reader (tools/io/pfm.hpp): its allocation must be bounded by the file.
#include "fuzz_input.hpp"
#include "tools/io/pfm.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return thinobs::fuzz::read_as_file(data, size, ".pfm", [](const std::filesystem::path& f) { thinobs::pfm::read(f); });
}
