// Every CSV reader of the data contract on the same bytes (host/io/csv.hpp).
#include "fuzz_input.hpp"
#include "host/io/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return thinobs::fuzz::read_as_file(data, size, ".csv", [](const std::filesystem::path& f) {
    const thinobs::Reporter quiet = [](thinobs::Severity, const std::string&) {};
    thinobs::csv::read_imu(f, quiet);
    thinobs::csv::read_poses(f, quiet);
    thinobs::csv::read_ground_truth(f, quiet);
    thinobs::csv::read_sonar(f, 9, quiet);
    thinobs::csv::read_gt_frames(f, quiet);
    thinobs::csv::read_result_frames(f, quiet);
    thinobs::csv::read_image_list(f, quiet);
  });
}
