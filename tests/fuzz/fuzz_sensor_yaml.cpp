// The sensor.yaml and volume readers on the same bytes (host/io/sensor_yaml.hpp).
#include "fuzz_input.hpp"
#include "host/io/sensor_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto each = [&](auto read) { thinobs::fuzz::read_as_file(data, size, ".yaml", read); };
  each([](const std::filesystem::path& f) { thinobs::yaml::read_camera(f); });
  each([](const std::filesystem::path& f) { thinobs::yaml::read_imu(f); });
  each([](const std::filesystem::path& f) { thinobs::yaml::read_sonar(f); });
  each([](const std::filesystem::path& f) { thinobs::yaml::read_volume(f); });
  return 0;
}
