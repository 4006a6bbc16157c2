// The detector's configuration reader (host/pipeline/config.hpp): a value it accepts is
// inside its domain, which the Detector checks again.
#include "fuzz_input.hpp"
#include "host/pipeline/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return thinobs::fuzz::read_as_file(data, size, ".yaml", [](const std::filesystem::path& f) {
    thinobs::DetectorConfig c;
    thinobs::load_config(f, c);
    if (thinobs::config_problem(c)) {
      std::fprintf(stderr, "fuzz: load_config accepted a configuration outside its domain\n");
      std::abort();
    }
  });
}
