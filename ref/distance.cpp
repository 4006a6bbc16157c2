#include "ref/distance.hpp"

#include <algorithm>
#include <climits>

namespace thinobs::ref {

void distance(const EdgeMap& edges, const DistanceParams& params, DistanceField& out) {
  const int W = edges.mask.cols, H = edges.mask.rows;
  const int R = std::max(0, params.max_px), R2 = R * R;
  out.squared.create(H, W);
  out.nearest.create(H, W);

  // Phase 1, per column: the nearest edge in the same column (the upper one
  // on a tie), its row and squared distance; farther than R counts as none.
  cv::Mat1i col_sq(H, W), col_row(H, W);
  for (int x = 0; x < W; ++x) {
    int above = -1;
    for (int y = 0; y < H; ++y) {
      if (edges.mask(y, x)) above = y;
      col_row(y, x) = above;
    }
    int below = -1;
    for (int y = H - 1; y >= 0; --y) {
      if (edges.mask(y, x)) below = y;
      int row = col_row(y, x);
      if (below >= 0 && (row < 0 || below - y < y - row)) row = below;
      col_row(y, x) = row;
      col_sq(y, x) = row < 0 || (y - row) * (y - row) > R2 ? kFarSquared : (y - row) * (y - row);
    }
  }

  // Phase 2, per row: the least (x - i)^2 + G(i) over the columns i within R
  // of x (the leftmost column on a tie): exact, since an edge within R of a
  // pixel is within R in both directions.
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      int best = kFarSquared, arg = -1;
      for (int i = std::max(0, x - R); i <= std::min(W - 1, x + R); ++i) {
        const int v = (x - i) * (x - i) + col_sq(y, i);
        if (v < best) best = v, arg = i;
      }
      const bool none = best > R2;
      out.squared(y, x) = none ? INT_MAX : best;
      out.nearest(y, x) = none ? -1 : edges.index(col_row(y, arg), arg);
    }
}

}  // namespace thinobs::ref
