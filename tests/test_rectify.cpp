#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fixtures.hpp"
#include "host/io/sequence.hpp"

using namespace thinobs;

namespace {

// |y_left - y_right| of corners tracked from the left view into the right one
// (pyramidal Lucas-Kanade, sub-pixel; kept only when tracking back returns to the start).
std::vector<double> row_differences(const cv::Mat& left, const cv::Mat& right) {
  std::vector<cv::Point2f> pl, pr, back;
  cv::goodFeaturesToTrack(left, pl, 800, 0.01, 8);
  cv::cornerSubPix(left, pl, {5, 5}, {-1, -1}, {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01});
  std::vector<uchar> ok, ok_back;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(left, right, pl, pr, ok, err, {21, 21}, 3);
  cv::calcOpticalFlowPyrLK(right, left, pr, back, ok_back, err, {21, 21}, 3);
  std::vector<double> dy;
  for (std::size_t i = 0; i < pl.size(); ++i) {
    if (!ok[i] || !ok_back[i] || cv::norm(back[i] - pl[i]) > 0.1) continue;
    const double disparity = pl[i].x - pr[i].x;
    if (disparity < 0 || disparity > 120) continue;
    dy.push_back(std::abs(pl[i].y - pr[i].y));
  }
  std::sort(dy.begin(), dy.end());
  return dy;
}

}  // namespace

TEST(Rectify, EurocPairGetsRowAlignedEpipolarLines) {
  const Sequence s = Sequence::open(test::data_dir() / "euroc-v1-01-excerpt");
  ASSERT_FALSE(s.rectifier().pass_through());
  const auto f = s.load(0);
  ASSERT_TRUE(f);
  const auto dy = row_differences(f->left, f->right);
  ASSERT_GT(dy.size(), 100u);
  const double median = dy[dy.size() / 2], p90 = dy[dy.size() * 9 / 10];
  EXPECT_LT(median, 0.5);
  EXPECT_LT(p90, 1.0);
  // The raw pair is not row-aligned: the same test on it must see a larger error.
  const cv::Mat raw_l = cv::imread((test::data_dir() / "euroc-v1-01-excerpt/mav0/cam0/data/1403715273262142976.png").string(),
                                   cv::IMREAD_GRAYSCALE);
  const cv::Mat raw_r = cv::imread((test::data_dir() / "euroc-v1-01-excerpt/mav0/cam1/data/1403715273262142976.png").string(),
                                   cv::IMREAD_GRAYSCALE);
  const auto raw = row_differences(raw_l, raw_r);
  ASSERT_GT(raw.size(), 100u);
  EXPECT_GT(raw[raw.size() / 2], 2 * median);
  RecordProperty("rectified_median_dy", std::to_string(median));
  RecordProperty("raw_median_dy", std::to_string(raw[raw.size() / 2]));
}

TEST(Rectify, RectifiedPairPassesThroughBitForBit) {
  const auto dir = test::generated("pole", 2);
  const Sequence s = Sequence::open(dir);
  ASSERT_TRUE(s.rectifier().pass_through());
  const auto f = s.load(1);
  ASSERT_TRUE(f);
  const std::string name = std::to_string(f->t) + ".png";
  const cv::Mat l = cv::imread((dir / "mav0/cam0/data" / name).string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat r = cv::imread((dir / "mav0/cam1/data" / name).string(), cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(l.size(), f->left.size());
  EXPECT_EQ(std::memcmp(l.data, f->left.data, l.total()), 0);
  EXPECT_EQ(std::memcmp(r.data, f->right.data, r.total()), 0);
  EXPECT_EQ(s.geometry().cx, s.left_camera().cu);
}

TEST(Rectify, AlreadyRectifiedNeedsEveryCondition) {
  PinholeCamera l;
  l.width = 640, l.height = 480, l.fu = l.fv = 500, l.cu = 319.5, l.cv = 239.5;
  PinholeCamera r = l;
  r.T_BS.translation() = Eigen::Vector3d(0.12, 0, 0);
  EXPECT_TRUE(Rectifier::already_rectified(l, r));
  PinholeCamera d = r;
  d.distortion[0] = 1e-3;
  EXPECT_FALSE(Rectifier::already_rectified(l, d));
  PinholeCamera k = r;
  k.fu = 501;
  EXPECT_FALSE(Rectifier::already_rectified(l, k));
  PinholeCamera rot = r;
  rot.T_BS.linear() = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_FALSE(Rectifier::already_rectified(l, rot));
  PinholeCamera up = r;
  up.T_BS.translation().y() = 0.01;
  EXPECT_FALSE(Rectifier::already_rectified(l, up));
  // Rectifying a slightly rotated pair gives the baseline back.
  const Rectifier rect(l, rot);
  EXPECT_NEAR(rect.geometry().baseline, 0.12, 1e-9);
}

TEST(Rectify, ASwappedOrStackedPairIsNamed) {
  PinholeCamera l;
  l.width = 640, l.height = 480, l.fu = l.fv = 500, l.cu = 319.5, l.cv = 239.5;
  const auto error_of = [&](const PinholeCamera& r) {
    try {
      Rectifier rect(l, r);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  PinholeCamera swapped = l;
  swapped.T_BS.translation() = Eigen::Vector3d(-0.12, 0, 0);
  EXPECT_NE(error_of(swapped).find("the cameras look swapped"), std::string::npos) << error_of(swapped);
  PinholeCamera stacked = l;
  stacked.T_BS.translation() = Eigen::Vector3d(0.01, 0.12, 0);
  EXPECT_NE(error_of(stacked).find("not beside it along x"), std::string::npos) << error_of(stacked);
  PinholeCamera same = l;
  EXPECT_NE(error_of(same).find("at the same place"), std::string::npos) << error_of(same);
  PinholeCamera apart = l;
  apart.T_BS.translation() = Eigen::Vector3d(0.12, 0, 0);
  apart.T_BS.linear() = Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NE(error_of(apart).find("degrees apart"), std::string::npos) << error_of(apart);
  PinholeCamera good = l;
  good.T_BS.translation() = Eigen::Vector3d(0.12, 0.002, 0);
  EXPECT_EQ(error_of(good), "accepted");
}
