#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "host/io/csv.hpp"

using namespace thinobs;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Csv, ReadsImuRowsWithCommentsAndCrLf) {
  const auto dir = test::scratch("csv_ok");
  test::write_file(dir / "imu.csv", "#timestamp [ns],wx,wy,wz,ax,ay,az\r\n10,0.1,0.2,0.3,1,2,3\r\n\r\n20,0.1,0,0,0,0,9.81\r\n");
  std::vector<std::string> reports;
  const auto imu = csv::read_imu(dir / "imu.csv", [&](Severity, const std::string& m) { reports.push_back(m); });
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_EQ(imu[0].t, 10);
  EXPECT_DOUBLE_EQ(imu[0].gyro.z(), 0.3);
  EXPECT_DOUBLE_EQ(imu[1].accel.z(), 9.81);
  EXPECT_TRUE(reports.empty());
}

// A bad row costs that row, never the run: it is reported by file:line, why,
// and "row skipped", and the rows around it are read.
TEST(Csv, BadRowsAreReportedAndSkipped) {
  const auto dir = test::scratch("csv_bad_rows");
  const auto rows_of = [&](const std::string& name, const std::string& text, auto read) {
    test::write_file(dir / name, text);
    std::vector<std::string> said;
    const auto got = read(dir / name, [&](Severity, const std::string& m) { said.push_back(m); });
    return std::make_pair(got.size(), said);
  };
  const auto expect_one = [](const std::pair<std::size_t, std::vector<std::string>>& r, std::size_t kept,
                             const std::string& message) {
    EXPECT_EQ(r.first, kept);
    ASSERT_EQ(r.second.size(), 1u);
    EXPECT_NE(r.second[0].find(message), std::string::npos) << r.second[0];
    EXPECT_NE(r.second[0].find("; row skipped"), std::string::npos) << r.second[0];
  };
  const auto imu = [](const std::filesystem::path& f, const Reporter& r) { return csv::read_imu(f, r); };
  const auto odom = [](const std::filesystem::path& f, const Reporter& r) { return csv::read_poses(f, r); };
  const auto gt = [](const std::filesystem::path& f, const Reporter& r) { return csv::read_gt_frames(f, r); };
  const auto sonar = [](const std::filesystem::path& f, const Reporter& r) { return csv::read_sonar(f, 2, r); };
  const auto images = [](const std::filesystem::path& f, const Reporter& r) { return csv::read_image_list(f, r); };
  // A truncated last line (a recording cut short).
  expect_one(rows_of("imu.csv", "10,0,0,0,0,0,9.8\n20,0,0,0,0,0,9.8\n30,0,0.1", imu), 2, "imu.csv:3: expected 7 columns, found 3");
  // A NaN measurement is no measurement.
  expect_one(rows_of("imu_nan.csv", "10,nan,0,0,0,0,9.8\n20,0,0,0,0,0,9.8\n", imu), 1,
             "imu_nan.csv:1: column 2: 'nan' is not a finite number");
  expect_one(rows_of("odom.csv", "#t,px,py,pz,qw,qx,qy,qz\n1,0,0,0,1,0,0,0\n2,0,0,0,1,0\n3,0,0,0,1,0,0,0\n", odom), 2,
             "odom.csv:3: expected 8 columns, found 6");
  expect_one(rows_of("odom_q.csv", "1,0,0,0,1,0,0,0\n2,0,0,0,0,0,0,0\n", odom), 1, "odom_q.csv:2: quaternion is not of unit length");
  expect_one(rows_of("frames.csv", "#t,a,b,c,d\n1,0,nan,0,nan\n2,1,1.5x,0,3\n", gt), 1, "frames.csv:3: column 3");
  expect_one(rows_of("flag.csv", "1,2,nan,0,nan\n", gt), 0, "flag.csv:1: column 2: expected 0 or 1");
  // One negative sonar range; NaN stays "no echo".
  expect_one(rows_of("sonar.csv", "10,1.5,nan\n20,-1,2\n30,1,2\n", sonar), 2,
             "sonar.csv:2: column 2: sonar range -1 is not a distance");
  expect_one(rows_of("data.csv", "10,a.png\n20," + std::string(300, 'x') + ".png\n30,c.png\n", images), 2,
             "data.csv:2: file name is not a file name (304 bytes)");
}

TEST(Csv, TimestampsOutOfOrderAreReportedAndDropped) {
  const auto dir = test::scratch("csv_order");
  test::write_file(dir / "data.csv", "#timestamp [ns],filename\n100,a.png\n300,c.png\n200,b.png\n300,d.png\n400,e.png\n");
  std::vector<std::string> reports;
  const auto list = csv::read_image_list(dir / "data.csv", [&](Severity, const std::string& m) { reports.push_back(m); });
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].filename, "a.png");
  EXPECT_EQ(list[1].filename, "c.png");
  EXPECT_EQ(list[2].filename, "e.png");
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_NE(reports[0].find("data.csv:4"), std::string::npos) << reports[0];
  EXPECT_NE(reports[1].find("data.csv:5"), std::string::npos) << reports[1];
}

TEST(Csv, MissingFileIsNamed) {
  EXPECT_NE(error_of([] { csv::read_imu("/nonexistent/imu0/data.csv", [](thinobs::Severity, const std::string&) {}); })
                .find("/nonexistent/imu0/data.csv"),
            std::string::npos);
}

TEST(Csv, WriterRoundTripsNumbersAndNaN) {
  EXPECT_EQ(csv::Writer::number(0.1), "0.1");
  EXPECT_EQ(csv::Writer::number(std::nan("")), "nan");
  const double v = 1.0 / 3.0;
  EXPECT_EQ(std::stod(csv::Writer::number(v)), v);
}
