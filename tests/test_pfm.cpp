#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "fixtures.hpp"
#include "host/report.hpp"
#include "tools/io/pfm.hpp"

using namespace thinobs;

namespace {
cv::Mat1f pattern(int w, int h) {
  cv::Mat1f m(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m(y, x) = static_cast<float>(y * 1000 + x) + 0.25f;
  m(0, 0) = std::numeric_limits<float>::quiet_NaN();
  m(h - 1, w - 1) = std::numeric_limits<float>::infinity();
  return m;
}
std::string bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
bool same(const cv::Mat1f& a, const cv::Mat1f& b) {
  return a.size() == b.size() && std::memcmp(a.data, b.data, a.total() * sizeof(float)) == 0;
}
}  // namespace

TEST(Pfm, LittleEndianRoundTripIsBitExact) {
  const auto dir = test::scratch("pfm_le");
  const cv::Mat1f m = pattern(7, 3);
  pfm::write(dir / "a.pfm", m);
  EXPECT_EQ(bytes(dir / "a.pfm").substr(0, 10), "Pf\n7 3\n-1\n");
  EXPECT_TRUE(same(pfm::read(dir / "a.pfm"), m));
}

TEST(Pfm, BigEndianRoundTripIsBitExact) {
  const auto dir = test::scratch("pfm_be");
  const cv::Mat1f m = pattern(5, 4);
  pfm::write(dir / "b.pfm", m, pfm::ByteOrder::big);
  EXPECT_EQ(bytes(dir / "b.pfm").substr(0, 9), "Pf\n5 4\n1\n");
  EXPECT_TRUE(same(pfm::read(dir / "b.pfm"), m));
}

TEST(Pfm, RowsAreStoredBottomToTop) {
  const auto dir = test::scratch("pfm_rows");
  const cv::Mat1f m = pattern(2, 3);  // top row starts with NaN, bottom row is 2000.25, 2001.25
  pfm::write(dir / "c.pfm", m);
  const std::string b = bytes(dir / "c.pfm");
  float first;
  std::memcpy(&first, b.data() + std::string("Pf\n2 3\n-1\n").size(), 4);  // host is little-endian
  EXPECT_EQ(first, 2000.25f);
}

TEST(Pfm, ReadsHandWrittenBigEndianWithScale) {
  const auto dir = test::scratch("pfm_hand");
  // Scale 2.5 (positive: big-endian), one value 1.0f = 3f 80 00 00.
  std::ofstream(dir / "d.pfm", std::ios::binary) << "Pf\n1 1\n2.5\n" << std::string("\x3f\x80\x00\x00", 4);
  const cv::Mat m = pfm::read(dir / "d.pfm");
  EXPECT_EQ(m.at<float>(0, 0), 1.0f);
}

TEST(Pfm, ColourPfmHasThreeChannels) {
  const auto dir = test::scratch("pfm_colour");
  cv::Mat3f m(2, 2, cv::Vec3f(1, 2, 3));
  pfm::write(dir / "e.pfm", m);
  const cv::Mat r = pfm::read(dir / "e.pfm");
  EXPECT_EQ(r.type(), CV_32FC3);
  EXPECT_EQ(r.at<cv::Vec3f>(1, 1)[2], 3.0f);
}

TEST(Pfm, TruncatedOrBadFilesNameTheFile) {
  const auto dir = test::scratch("pfm_bad");
  std::ofstream(dir / "short.pfm", std::ios::binary) << "Pf\n4 4\n-1\n" << std::string(10, '\0');
  std::ofstream(dir / "magic.pfm", std::ios::binary) << "P5\n4 4\n255\n";
  std::ofstream(dir / "header.pfm", std::ios::binary) << "Pf\nfour 4\n-1\n";
  for (const char* name : {"short.pfm", "magic.pfm", "header.pfm", "missing.pfm"}) {
    try {
      pfm::read(dir / name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

// A header that claims more than the file holds is refused before anything is
// allocated (65536 x 65536 would be 16 GiB for a one-channel map).
TEST(Pfm, AHeaderLargerThanTheFileIsRefusedBeforeAllocating) {
  const auto dir = test::scratch("pfm_huge");
  std::ofstream(dir / "huge.pfm", std::ios::binary) << "Pf\n65536 65536\n-1\n" << std::string(100000, '\0');
  try {
    pfm::read(dir / "huge.pfm");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("huge.pfm: PFM data is truncated: the header says 65536x65536"), std::string::npos)
        << e.what();
  }
}
