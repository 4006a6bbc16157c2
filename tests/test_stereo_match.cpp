// The stereo search's choice among its candidates (host/pipeline/stereo_match.hpp).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "host/pipeline/stereo_match.hpp"

using namespace thinobs;

namespace {

// Smooth random texture, the right view the left shifted by `disparity` columns.
std::pair<cv::Mat1b, cv::Mat1b> shifted_pair(int disparity, unsigned seed = 3) {
  cv::Mat1f noise(60, 200);
  cv::RNG(seed).fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::GaussianBlur(noise, noise, cv::Size(), 1.5);
  cv::normalize(noise, noise, 20, 235, cv::NORM_MINMAX);
  cv::Mat1b left, right(60, 200, uchar(0));
  noise.convertTo(left, CV_8U);
  left(cv::Rect(disparity, 0, 200 - disparity, 60)).copyTo(right(cv::Rect(0, 0, 200 - disparity, 60)));
  return {left, right};
}

}  // namespace

TEST(StereoMatch, TheCandidateThatLooksLikeTheEdgeIsChosen) {
  const auto [left, right] = shifted_pair(17);
  const float t[] = {5.0f, 17.0f, 29.5f, 40.0f};
  const StereoChoice c = choose_stereo_match(left, right, 120, 30, t, 4, {});
  ASSERT_EQ(c.count, 1);
  EXPECT_EQ(c.places, 1);
  EXPECT_FLOAT_EQ(c.mean, 17.0f);
  EXPECT_GT(c.best, 0.95);
}

TEST(StereoMatch, CandidatesOfEqualMeritAtSeveralPlacesMeasureNothing) {
  // A fence: the same bar every 20 columns, both views alike at each.
  cv::Mat1b left(60, 200, uchar(200));
  for (int x = 5; x < 200; x += 20) left.colRange(x, x + 3).setTo(40);
  cv::Mat1b right = left.clone();  // disparity 0, 20, 40, ... look the same
  const float t[] = {0.0f, 20.0f, 40.0f};
  const StereoChoice c = choose_stereo_match(left, right, 105, 30, t, 3, {});
  EXPECT_EQ(c.count, 3);
  EXPECT_EQ(c.places, 3) << "ambiguous: the detector takes no measurement";
  // The same edge on neighbouring rows is one place, its candidates within a pixel.
  const float same[] = {17.2f, 17.0f, 16.8f};
  const StereoChoice one = stereo_places(same, 3, {});
  EXPECT_EQ(one.places, 1);
  EXPECT_NEAR(one.mean, 17.0, 1e-6);
}

TEST(StereoMatch, NothingLikeTheEdgeIsNoMatch) {
  const auto [left, right] = shifted_pair(17);
  cv::Mat1b flipped;
  cv::flip(right, flipped, 0);  // another texture altogether
  StereoMatchParams p;
  p.min_correlation = 0.8;
  const float t[] = {17.0f};
  EXPECT_EQ(choose_stereo_match(left, flipped, 120, 30, t, 1, p).count, 0);
  EXPECT_EQ(choose_stereo_match(left, right, 120, 30, t, 1, p).count, 1);
}
