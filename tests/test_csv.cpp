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
  test::write_file(dir / "imu.csv", "#timestamp [ns],wx,wy,wz,ax,ay,az\r\n10,0.1,0.2,0.3,1,2,3\r\n\r\n20,nan,0,0,0,0,9.81\r\n");
  std::vector<std::string> reports;
  const auto imu = csv::read_imu(dir / "imu.csv", [&](const std::string& m) { reports.push_back(m); });
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_EQ(imu[0].t, 10);
  EXPECT_DOUBLE_EQ(imu[0].gyro.z(), 0.3);
  EXPECT_TRUE(std::isnan(imu[1].gyro.x()));
  EXPECT_DOUBLE_EQ(imu[1].accel.z(), 9.81);
  EXPECT_TRUE(reports.empty());
}

TEST(Csv, WrongColumnCountNamesFileAndLine) {
  const auto dir = test::scratch("csv_cols");
  test::write_file(dir / "odom.csv", "#t,px,py,pz,qw,qx,qy,qz\n1,0,0,0,1,0,0,0\n2,0,0,0,1,0\n");
  const std::string e = error_of([&] { csv::read_poses(dir / "odom.csv", [](const std::string&) {}); });
  EXPECT_NE(e.find("odom.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 8 columns, found 6"), std::string::npos) << e;
}

TEST(Csv, BadNumberNamesFileLineAndColumn) {
  const auto dir = test::scratch("csv_num");
  test::write_file(dir / "frames.csv", "#t,a,b,c,d\n1,0,nan,0,nan\n2,1,1.5x,0,3\n");
  const std::string e = error_of([&] { csv::read_gt_frames(dir / "frames.csv", [](const std::string&) {}); });
  EXPECT_NE(e.find("frames.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("column 3"), std::string::npos) << e;
}

TEST(Csv, FlagThatIsNotZeroOrOneIsAnError) {
  const auto dir = test::scratch("csv_flag");
  test::write_file(dir / "frames.csv", "1,2,nan,0,nan\n");
  EXPECT_NE(error_of([&] { csv::read_gt_frames(dir / "frames.csv", [](const std::string&) {}); }).find("frames.csv:1"),
            std::string::npos);
}

TEST(Csv, TimestampsOutOfOrderAreReportedAndDropped) {
  const auto dir = test::scratch("csv_order");
  test::write_file(dir / "data.csv", "#timestamp [ns],filename\n100,a.png\n300,c.png\n200,b.png\n300,d.png\n400,e.png\n");
  std::vector<std::string> reports;
  const auto list = csv::read_image_list(dir / "data.csv", [&](const std::string& m) { reports.push_back(m); });
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].filename, "a.png");
  EXPECT_EQ(list[1].filename, "c.png");
  EXPECT_EQ(list[2].filename, "e.png");
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_NE(reports[0].find("data.csv:4"), std::string::npos) << reports[0];
  EXPECT_NE(reports[1].find("data.csv:5"), std::string::npos) << reports[1];
}

TEST(Csv, MissingFileIsNamed) {
  EXPECT_NE(error_of([] { csv::read_imu("/nonexistent/imu0/data.csv", [](const std::string&) {}); })
                .find("/nonexistent/imu0/data.csv"),
            std::string::npos);
}

TEST(Csv, WriterRoundTripsNumbersAndNaN) {
  EXPECT_EQ(csv::Writer::number(0.1), "0.1");
  EXPECT_EQ(csv::Writer::number(std::nan("")), "nan");
  const double v = 1.0 / 3.0;
  EXPECT_EQ(std::stod(csv::Writer::number(v)), v);
}
