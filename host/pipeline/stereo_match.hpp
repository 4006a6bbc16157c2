#pragma once
// Which of a stereo search's candidates is the edge's partner: the search
// (stage 3) lists every edge of the right view's row that passes the
// gradient checks; here each is compared with the left edge by the
// normalised cross-correlation of the two views' grey levels around them.
// The candidates of equal merit with the best give the measurement when they
// lie at one place (one clear winner, or the same edge on neighbouring rows).
// When they lie at several (a fence's bars, a repeated texture), no
// disparity is measured: the mean of two bars is neither, and fused as one
// Gaussian it pulls the depth between them, where the next frame's narrower
// search then keeps it on the wrong bar.
#include <opencv2/core.hpp>

namespace thinobs {

struct StereoMatchParams {
  int window_radius = 2;  // px: (2r + 1)^2 pixels compared
  // A candidate is of equal merit with the best when its dissimilarity
  // (1 - ZNCC) is within this factor of the best's, plus equal_merit_floor.
  double equal_merit_factor = 1.5;
  double equal_merit_floor = 0.02;
  double min_correlation = 0.0;  // a best candidate below this is no match at all
  double same_place_px = 1.0;    // equal-merit candidates closer than this are one place
  // 1: a propagated edge's candidates (within its 2-sigma interval) are
  // compared too; 0: they are taken by where they lie (stereo_places), and
  // only a new edge's, over its whole row, are compared.
  int compare_propagated = 1;
};

struct StereoChoice {
  int count = 0;        // candidates of equal merit (0: none good enough)
  int places = 0;       // the places they lie at (more than 1: ambiguous, no measurement)
  double mean = 0;      // their mean position along the search (the disparity of a stereo row search)
  double variance = 0;  // of their positions, px^2
  double best = -1;     // the best correlation
};

// The left edge's pixel (x, y); candidate k lies at position t[k] of a
// search from the edge along its row to the left: its window in the right
// view is centred at x - t[k] (linear interpolation along the row).
StereoChoice choose_stereo_match(const cv::Mat1b& left, const cv::Mat1b& right, int x, int y, const float* t, int n,
                                 const StereoMatchParams& p);
// The same without the comparison: every candidate is of equal merit.
StereoChoice stereo_places(const float* t, int n, const StereoMatchParams& p);

}  // namespace thinobs
