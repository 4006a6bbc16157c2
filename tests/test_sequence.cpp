#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "host/io/sequence.hpp"

using namespace thinobs;
namespace fs = std::filesystem;

namespace {
struct Collect {
  std::vector<std::string> messages;
  Reporter reporter() {
    return [this](Severity, const std::string& m) { messages.push_back(m); };
  }
};
}  // namespace

TEST(Sequence, ReadsAGeneratedSequenceCompletely) {
  const fs::path dir = test::generated("cable", 4);
  Collect c;
  const Sequence s = Sequence::open(dir, c.reporter());
  EXPECT_TRUE(c.messages.empty());
  EXPECT_TRUE(s.stereo());
  EXPECT_EQ(s.frame_count(), 4u);
  EXPECT_TRUE(s.rectifier().pass_through());
  EXPECT_NEAR(s.geometry().baseline, 0.12, 1e-12);
  EXPECT_EQ(s.geometry().fx, 250);
  EXPECT_FALSE(s.imu().empty());
  EXPECT_FALSE(s.odometry().empty());
  ASSERT_TRUE(s.sonar_ring());
  EXPECT_EQ(s.sonar_ring()->count(), 9);
  EXPECT_FALSE(s.ground_truth().empty());
  ASSERT_TRUE(s.volume());
  EXPECT_EQ(s.gt_frames().size(), 4u);
  const auto f = s.load(2);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->left.size(), cv::Size(320, 240));
  EXPECT_EQ(f->right.type(), CV_8UC1);
  EXPECT_TRUE(fs::exists(s.gt_disparity_file(f->t)));
}

TEST(Sequence, ReadsRealEurocWithoutExtras) {
  Collect c;
  const Sequence s = Sequence::open(test::data_dir() / "euroc-v1-01-excerpt", c.reporter());
  EXPECT_TRUE(c.messages.empty());
  EXPECT_EQ(s.frame_count(), 5u);
  EXPECT_FALSE(s.rectifier().pass_through());
  EXPECT_EQ(s.imu().size(), 59u);
  EXPECT_TRUE(s.odometry().empty());
  EXPECT_FALSE(s.sonar_ring());
  EXPECT_FALSE(s.volume());
  EXPECT_NEAR(s.geometry().baseline, 0.110, 0.002);  // EuRoC's stereo baseline is about 11 cm
}

TEST(Sequence, MissingOrUnreadableImageSkipsOnlyThatFrame) {
  const fs::path dir = test::copy_of(test::generated("cable", 4), "seq_missing_image");
  const Sequence probe = Sequence::open(dir);
  const std::string t1 = std::to_string(probe.timestamp(1)), t3 = std::to_string(probe.timestamp(3));
  fs::remove(dir / "mav0/cam1/data" / (t1 + ".png"));
  test::write_file(dir / "mav0/cam0/data" / (t3 + ".png"), "not a png");
  Collect c;
  const Sequence s = Sequence::open(dir, c.reporter());
  EXPECT_TRUE(s.load(0));
  EXPECT_FALSE(s.load(1));
  EXPECT_TRUE(s.load(2));
  EXPECT_FALSE(s.load(3));
  ASSERT_EQ(c.messages.size(), 2u);
  EXPECT_NE(c.messages[0].find(t1 + ".png (frame 1"), std::string::npos) << c.messages[0];
  EXPECT_NE(c.messages[0].find("missing"), std::string::npos);
  EXPECT_NE(c.messages[1].find("cannot be decoded"), std::string::npos) << c.messages[1];
  EXPECT_NE(c.messages[1].find("cam0/data.csv:5"), std::string::npos) << c.messages[1];
}

TEST(Sequence, MalformedFilesStopBeforeAnyWork) {
  const fs::path good = test::generated("cable", 4);
  {
    const fs::path dir = test::copy_of(good, "seq_bad_yaml");
    test::write_file(dir / "mav0/cam1/sensor.yaml", "%YAML:1.0\nintrinsics: [1, 2\n");
    EXPECT_THROW(Sequence::open(dir), InputError);
  }
  {
    // A bad row is not a bad file: it is reported and the sequence opens.
    const fs::path dir = test::copy_of(good, "seq_bad_csv");
    std::ofstream(dir / "mav0/sonar0/data.csv", std::ios::app) << "12,1,2\n";
    Collect c;
    EXPECT_EQ(Sequence::open(dir, c.reporter()).frame_count(), Sequence::open(good).frame_count());
    ASSERT_EQ(c.messages.size(), 1u);
    EXPECT_NE(c.messages[0].find("sonar0/data.csv:"), std::string::npos) << c.messages[0];
  }
  {
    // A sequence with no frame is an error, not an empty success.
    const fs::path dir = test::copy_of(good, "seq_no_frames");
    test::write_file(dir / "mav0/cam0/data.csv", "#timestamp [ns],filename\n");
    try {
      Sequence::open(dir);
      ADD_FAILURE() << "a sequence without frames was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("cam0/data.csv: lists no frame"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(Sequence::open(test::scratch("not_a_sequence")), InputError);
}

TEST(Sequence, FramesWithoutAPartnerOrOutOfOrderAreReported) {
  const fs::path dir = test::copy_of(test::generated("cable", 4), "seq_order");
  const Sequence probe = Sequence::open(dir);
  const std::string t0 = std::to_string(probe.timestamp(0)), t2 = std::to_string(probe.timestamp(2));
  // cam1 loses frame 2; cam0 lists frame 0 again at the end.
  std::ifstream in(dir / "mav0/cam1/data.csv");
  std::string all, line;
  while (std::getline(in, line))
    if (line.find(t2) == std::string::npos) all += line + "\n";
  in.close();
  test::write_file(dir / "mav0/cam1/data.csv", all);
  std::ofstream(dir / "mav0/cam0/data.csv", std::ios::app) << t0 << "," << t0 << ".png\n";
  Collect c;
  const Sequence s = Sequence::open(dir, c.reporter());
  EXPECT_EQ(s.frame_count(), 3u);
  EXPECT_EQ(s.dropped_rows(), 2) << "the row back in time and the frame without a partner";
  ASSERT_EQ(c.messages.size(), 2u);
  EXPECT_NE(c.messages[0].find("not after"), std::string::npos) << c.messages[0];
  EXPECT_NE(c.messages[1].find("no cam1 image"), std::string::npos) << c.messages[1];
}
