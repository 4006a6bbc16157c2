#include "host/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace thinobs::csv {
namespace fs = std::filesystem;

std::string Writer::fields(const Eigen::Vector3d& v) { return "," + number(v.x()) + "," + number(v.y()) + "," + number(v.z()); }

std::string Writer::fields(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return fields(Eigen::Vector3d(T.translation())) + "," + number(q.w()) + "," + number(q.x()) + "," + number(q.y()) + "," +
         number(q.z());
}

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

// A measurement's field: NaN is no measurement (sonar's "no echo" is read with to_double).
double finite(const Row& r, int c, const fs::path& f) {
  const double v = to_double(r, c, f);
  if (!std::isfinite(v))
    throw InputError::at(f, r.line, "column " + std::to_string(c + 1) + ": '" + r.fields[c] + "' is not a finite number");
  return v;
}

Eigen::Quaterniond quaternion_wxyz(const Row& r, int c, const fs::path& f) {
  Eigen::Quaterniond q(finite(r, c, f), finite(r, c + 1, f), finite(r, c + 2, f), finite(r, c + 3, f));
  const double n = q.norm();
  if (!(n > 0.5 && n < 1.5)) throw InputError::at(f, r.line, "quaternion is not of unit length");
  return q.normalized();
}

Eigen::Vector3d vec3(const Row& r, int c, const fs::path& f) {
  return {finite(r, c, f), finite(r, c + 1, f), finite(r, c + 2, f)};
}

Eigen::Isometry3d pose(const Row& r, int c, const fs::path& f) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = vec3(r, c, f);
  T.linear() = quaternion_wxyz(r, c + 3, f).toRotationMatrix();
  return T;
}

}  // namespace

std::vector<Row> read(const fs::path& file) {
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

namespace {

// Every row through `parse` (Row -> a sample with a timestamp t). A row it
// refuses (wrong column count, a field that is no number, a value out of
// range, a NaN where a measurement must be) is reported by file:line and
// skipped, as is one that goes back in time: a bad row must not cost the run.
// Only a file that cannot be read stops it.
template <class Parse>
auto parse_rows(const fs::path& file, int columns, const Reporter& report, Parse parse, int optional_columns = 0) {
  std::vector<decltype(parse(Row{}))> out;
  for (const Row& r : read(file)) {
    try {
      const int n = static_cast<int>(r.fields.size());
      if (n < columns || n > columns + optional_columns)
        throw InputError::at(file, r.line, "expected " + std::to_string(columns) +
                                               (optional_columns ? " to " + std::to_string(columns + optional_columns) : "") +
                                               " columns, found " + std::to_string(n));
      auto sample = parse(r);
      if (!out.empty() && sample.t <= out.back().t)
        throw InputError::at(file, r.line, "timestamp " + std::to_string(sample.t) + " is not after the previous row's " +
                                               std::to_string(out.back().t));
      out.push_back(std::move(sample));
    } catch (const InputError& e) {
      report.warning(std::string(e.what()) + "; row skipped");
    }
  }
  return out;
}

}  // namespace

std::vector<ImuSample> read_imu(const fs::path& file, const Reporter& report) {
  return parse_rows(file, 7, report, [&](const Row& r) {
    return ImuSample{to_int64(r, 0, file), vec3(r, 1, file), vec3(r, 4, file)};
  });
}

std::vector<PoseSample> read_poses(const fs::path& file, const Reporter& report) {
  return parse_rows(file, 8, report, [&](const Row& r) { return PoseSample{to_int64(r, 0, file), pose(r, 1, file)}; });
}

std::vector<GroundTruthState> read_ground_truth(const fs::path& file, const Reporter& report) {
  return parse_rows(file, 17, report, [&](const Row& r) {
    return GroundTruthState{to_int64(r, 0, file), pose(r, 1, file), vec3(r, 8, file), vec3(r, 11, file),
                            vec3(r, 14, file)};
  });
}

std::vector<SonarReading> read_sonar(const fs::path& file, int count, const Reporter& report) {
  return parse_rows(file, count + 1, report, [&](const Row& r) {
    SonarReading s{to_int64(r, 0, file), {}};
    for (int i = 0; i < count; ++i) {
      const double v = to_double(r, i + 1, file);  // NaN: no echo
      if (!std::isnan(v) && !(v >= 0 && v < std::numeric_limits<double>::infinity()))
        throw InputError::at(file, r.line, "column " + std::to_string(i + 2) + ": sonar range " + r.fields[i + 1] +
                                               " is not a distance (NaN for no echo)");
      s.range_m.push_back(v);
    }
    return s;
  });
}

std::vector<GroundTruthFrame> read_gt_frames(const fs::path& file, const Reporter& report) {
  return parse_rows(file, 5, report, [&](const Row& r) {
    return GroundTruthFrame{to_int64(r, 0, file), to_bool01(r, 1, file), to_double(r, 2, file), to_bool01(r, 3, file),
                            to_double(r, 4, file)};
  });
}

std::vector<ResultFrame> read_result_frames(const fs::path& file, const Reporter& report) {
  return parse_rows(file, 8, report, [&](const Row& r) {
    ResultFrame f;
    f.t = to_int64(r, 0, file);
    f.vision_alarm = to_bool01(r, 1, file);
    f.sonar_alarm = to_bool01(r, 2, file);
    f.alarm = to_bool01(r, 3, file);
    f.n_edges = static_cast<int>(to_int64(r, 4, file));
    f.n_obstacle_edges = static_cast<int>(to_int64(r, 5, file));
    f.nearest_obstacle_m = to_double(r, 6, file);
    f.ms = to_double(r, 7, file);
    f.vision_ok = r.fields.size() < 9 || to_bool01(r, 8, file);  // a method that writes no flag saw every frame
    return f;
  }, 1);
}

std::vector<ImageEntry> read_image_list(const fs::path& file, const Reporter& report) {
  return parse_rows(file, 2, report, [&](const Row& r) {
    if (r.fields[1].empty()) throw InputError::at(file, r.line, "empty file name");
    // A name no file system holds (over 255 bytes, a NUL) would stop the run
    // where the frame is read; it is a bad row like any other.
    if (r.fields[1].size() > 255 || r.fields[1].find('\0') != std::string::npos)
      throw InputError::at(file, r.line, "file name is not a file name (" + std::to_string(r.fields[1].size()) + " bytes)");
    return ImageEntry{to_int64(r, 0, file), r.fields[1], r.line};
  });
}

}  // namespace thinobs::csv
