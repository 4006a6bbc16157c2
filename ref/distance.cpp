#include "ref/distance.hpp"

#include <climits>

namespace thinobs::ref {

namespace {

int floor_div(int a, int b) {  // b > 0
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

}  // namespace

void distance(const EdgeMap& edges, DistanceField& out) {
  const int W = edges.mask.cols, H = edges.mask.rows;
  out.squared.create(H, W);
  out.nearest.create(H, W);

  // Phase 1, per column: the squared distance to the nearest edge in the same
  // column and its row (the upper one on a tie).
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
      col_sq(y, x) = row < 0 ? kFarSquared : (y - row) * (y - row);
    }
  }

  // Phase 2, per row: the lower envelope of the parabolas (x - i)^2 + G(i).
  std::vector<int> s(W), t(W), argmin(W), minimum(W);
  for (int y = 0; y < H; ++y) {
    lower_envelope(col_sq.ptr<int>(y), W, s.data(), t.data(), argmin.data(), minimum.data());
    for (int u = 0; u < W; ++u) {
      const int i = argmin[u];
      const bool none = col_sq(y, i) >= kFarSquared;
      out.squared(y, u) = none ? INT_MAX : minimum[u];
      out.nearest(y, u) = none ? -1 : edges.index(col_row(y, i), i);
    }
  }
}

void lower_envelope(const int* G, int W, int* s, int* t, int* argmin, int* minimum) {
  if (W <= 0) return;
  const auto f = [&](int x, int i) { return (x - i) * (x - i) + G[i]; };
  const auto sep = [&](int i, int u) { return floor_div(u * u - i * i + G[u] - G[i], 2 * (u - i)); };
  int q = 0;
  s[0] = 0;
  t[0] = 0;
  for (int u = 1; u < W; ++u) {
    while (q >= 0 && f(t[q], s[q]) > f(t[q], u)) --q;
    if (q < 0) {
      q = 0;
      s[0] = u;
    } else {
      const int w = 1 + sep(s[q], u);
      if (w < W) {
        ++q;
        s[q] = u;
        t[q] = w;
      }
    }
  }
  for (int u = W - 1; u >= 0; --u) {
    argmin[u] = s[q];
    minimum[u] = f(u, s[q]);
    if (u == t[q]) --q;
  }
}

}  // namespace thinobs::ref
