#pragma once
// CSV files of the data contract: '#' header lines, comma-separated numbers,
// integer nanosecond timestamps in the first column. Errors name file:line.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "host/report.hpp"
#include "host/types.hpp"

namespace thinobs::csv {

struct Row {
  int line = 0;  // 1-based line number in the file
  std::vector<std::string> fields;
};

// Reads every data row (comments and blank lines skipped); throws InputError
// naming the file when it cannot be opened.
std::vector<Row> read(const std::filesystem::path& file);

// Parse one field; throws InputError naming file:line and the column.
std::int64_t to_int64(const Row& row, int column, const std::filesystem::path& file);
double to_double(const Row& row, int column, const std::filesystem::path& file);  // accepts nan
bool to_bool01(const Row& row, int column, const std::filesystem::path& file);

// Writes rows and flushes each, so that a run stopped midway leaves a valid file.
class Writer {
 public:
  Writer(const std::filesystem::path& file, const std::string& header);
  Writer& operator<<(const std::string& row);
  static std::string number(double v);  // shortest round-trip form, "nan" for NaN
  // A row's fields after its timestamp, each number in that form:
  // ",x,y,z" and ",p_x,p_y,p_z,q_w,q_x,q_y,q_z".
  static std::string fields(const Eigen::Vector3d& v);
  static std::string fields(const Eigen::Isometry3d& T);

 private:
  std::filesystem::path file_;
  std::ofstream out_;
};

// The headers of imu0/ and odom0/data.csv as EuRoC and DATA.md write them.
inline const char* const kImuHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],"
    "a_RS_S_z [m s^-2]";
inline const char* const kPoseHeader = "#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w,q_x,q_y,q_z";

// Readers for the contract's CSVs. A row that cannot be used (wrong column
// count, not a number, a NaN measurement, a negative range, a timestamp not
// after the last) is reported by file:line and skipped; only a file that
// cannot be opened throws.
std::vector<ImuSample> read_imu(const std::filesystem::path& file, const Reporter& report);
std::vector<PoseSample> read_poses(const std::filesystem::path& file, const Reporter& report);  // odom0
std::vector<GroundTruthState> read_ground_truth(const std::filesystem::path& file, const Reporter& report);
std::vector<SonarReading> read_sonar(const std::filesystem::path& file, int count, const Reporter& report);
std::vector<GroundTruthFrame> read_gt_frames(const std::filesystem::path& file, const Reporter& report);
std::vector<ResultFrame> read_result_frames(const std::filesystem::path& file, const Reporter& report);

struct ImageEntry {
  Timestamp t = 0;
  std::string filename;
  int line = 0;
};
std::vector<ImageEntry> read_image_list(const std::filesystem::path& file, const Reporter& report);

}  // namespace thinobs::csv
