#include "host/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace thinobs::csv {
namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

const std::string& field(const Row& row, int column, const fs::path& file) {
  if (column < 0 || column >= static_cast<int>(row.fields.size()))
    throw InputError::at(file, row.line, "missing column " + std::to_string(column + 1));
  return row.fields[column];
}

Eigen::Quaterniond quaternion_wxyz(const Row& r, int c, const fs::path& f) {
  Eigen::Quaterniond q(to_double(r, c, f), to_double(r, c + 1, f), to_double(r, c + 2, f), to_double(r, c + 3, f));
  const double n = q.norm();
  if (!(n > 0.5 && n < 1.5)) throw InputError::at(f, r.line, "quaternion is not of unit length");
  return q.normalized();
}

Eigen::Vector3d vec3(const Row& r, int c, const fs::path& f) {
  return {to_double(r, c, f), to_double(r, c + 1, f), to_double(r, c + 2, f)};
}

Eigen::Isometry3d pose(const Row& r, int c, const fs::path& f) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = vec3(r, c, f);
  T.linear() = quaternion_wxyz(r, c + 3, f).toRotationMatrix();
  return T;
}

}  // namespace

std::vector<Row> read(const fs::path& file, int columns) {
  std::ifstream in(file);
  if (!in) throw InputError::at(file, 0, "cannot open");
  std::vector<Row> rows;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const std::string t = trim(text);
    if (t.empty() || t[0] == '#') continue;
    Row row;
    row.line = line;
    std::stringstream ss(t);
    std::string f;
    while (std::getline(ss, f, ',')) row.fields.push_back(trim(f));
    if (!t.empty() && t.back() == ',') row.fields.emplace_back();
    if (columns > 0 && static_cast<int>(row.fields.size()) != columns)
      throw InputError::at(file, line, "expected " + std::to_string(columns) + " columns, found " +
                                           std::to_string(row.fields.size()));
    rows.push_back(std::move(row));
  }
  return rows;
}

std::int64_t to_int64(const Row& row, int column, const fs::path& file) {
  const std::string& s = field(row, column, file);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty())
    throw InputError::at(file, row.line, "column " + std::to_string(column + 1) + ": '" + s + "' is not an integer");
  return v;
}

double to_double(const Row& row, int column, const fs::path& file) {
  const std::string& s = field(row, column, file);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty())
    throw InputError::at(file, row.line, "column " + std::to_string(column + 1) + ": '" + s + "' is not a number");
  return v;
}

bool to_bool01(const Row& row, int column, const fs::path& file) {
  const std::int64_t v = to_int64(row, column, file);
  if (v != 0 && v != 1)
    throw InputError::at(file, row.line, "column " + std::to_string(column + 1) + ": expected 0 or 1");
  return v == 1;
}

std::vector<Row> in_time_order(std::vector<Row> rows, const fs::path& file, const Reporter& report) {
  std::vector<Row> kept;
  kept.reserve(rows.size());
  std::int64_t last = 0;
  for (auto& r : rows) {
    const std::int64_t t = to_int64(r, 0, file);
    if (!kept.empty() && t <= last) {
      report(file.string() + ":" + std::to_string(r.line) + ": timestamp " + std::to_string(t) +
             " is not after the previous row's " + std::to_string(last) + "; row skipped");
      continue;
    }
    last = t;
    kept.push_back(std::move(r));
  }
  return kept;
}

Writer::Writer(const fs::path& file, const std::string& header) : file_(file), out_(file) {
  if (!out_) throw InputError::at(file, 0, "cannot create");
  out_ << header << "\n";
  out_.flush();
}

Writer& Writer::operator<<(const std::string& row) {
  out_ << row << "\n";
  out_.flush();
  if (!out_) throw InputError::at(file_, 0, "write failed");
  return *this;
}

std::string Writer::number(double v) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  return std::string(buf, end);
}

std::vector<ImuSample> read_imu(const fs::path& file, const Reporter& report) {
  std::vector<ImuSample> out;
  for (const Row& r : in_time_order(read(file, 7), file, report))
    out.push_back({to_int64(r, 0, file), vec3(r, 1, file), vec3(r, 4, file)});
  return out;
}

std::vector<PoseSample> read_poses(const fs::path& file, const Reporter& report) {
  std::vector<PoseSample> out;
  for (const Row& r : in_time_order(read(file, 8), file, report)) out.push_back({to_int64(r, 0, file), pose(r, 1, file)});
  return out;
}

std::vector<GroundTruthState> read_ground_truth(const fs::path& file, const Reporter& report) {
  std::vector<GroundTruthState> out;
  for (const Row& r : in_time_order(read(file, 17), file, report))
    out.push_back({to_int64(r, 0, file), pose(r, 1, file), vec3(r, 8, file), vec3(r, 11, file), vec3(r, 14, file)});
  return out;
}

std::vector<SonarReading> read_sonar(const fs::path& file, int count, const Reporter& report) {
  std::vector<SonarReading> out;
  for (const Row& r : in_time_order(read(file, count + 1), file, report)) {
    SonarReading s{to_int64(r, 0, file), {}};
    for (int i = 0; i < count; ++i) {
      const double v = to_double(r, i + 1, file);
      if (!std::isnan(v) && v < 0) throw InputError::at(file, r.line, "negative sonar range");
      s.range_m.push_back(v);
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<GroundTruthFrame> read_gt_frames(const fs::path& file, const Reporter& report) {
  std::vector<GroundTruthFrame> out;
  for (const Row& r : in_time_order(read(file, 5), file, report))
    out.push_back({to_int64(r, 0, file), to_bool01(r, 1, file), to_double(r, 2, file), to_bool01(r, 3, file),
                   to_double(r, 4, file)});
  return out;
}

std::vector<ResultFrame> read_result_frames(const fs::path& file, const Reporter& report) {
  std::vector<ResultFrame> out;
  for (const Row& r : in_time_order(read(file, 8), file, report)) {
    ResultFrame f;
    f.t = to_int64(r, 0, file);
    f.vision_alarm = to_bool01(r, 1, file);
    f.sonar_alarm = to_bool01(r, 2, file);
    f.alarm = to_bool01(r, 3, file);
    f.n_edges = static_cast<int>(to_int64(r, 4, file));
    f.n_obstacle_edges = static_cast<int>(to_int64(r, 5, file));
    f.nearest_obstacle_m = to_double(r, 6, file);
    f.ms = to_double(r, 7, file);
    out.push_back(f);
  }
  return out;
}

std::vector<ImageEntry> read_image_list(const fs::path& file, const Reporter& report) {
  std::vector<ImageEntry> out;
  for (const Row& r : in_time_order(read(file, 2), file, report)) {
    if (r.fields[1].empty()) throw InputError::at(file, r.line, "empty file name");
    out.push_back({to_int64(r, 0, file), r.fields[1], r.line});
  }
  return out;
}

}  // namespace thinobs::csv
