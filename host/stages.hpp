#pragma once
// The data-parallel stages' parameters and data, defined once and shared by
// the three backends (ref/ scalar, simd/ xsimd, kernels/ OpenCL C):
//   1 edges:    Gaussian scale space, DoG zero crossings, hysteresis linking
//   2 distance: exact Euclidean distance transform with the nearest edge
//   3 search:   edges along segments of the other view (epipolar or stereo)
//
// Arithmetic is fixed-point wherever a decision is taken (blur, DoG, gradient,
// thresholds, distances), so that every backend takes the same decisions
// bit for bit; only the real-valued search statistics carry a tolerance.
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace thinobs {

// --- 1. edges --------------------------------------------------------------

struct EdgeParams {
  double sigma0 = 1.7818;       // px: the finer Gaussian (REBVO's figure)
  double sigma_ratio = 1.2599;  // the coarser Gaussian's sigma over sigma0
  double high_threshold = 8.0;  // gradient magnitude of a strong edge [grey levels / px]
  double low_threshold = 4.0;   // of a weak edge, kept when 8-connected to a strong one
};

// The integer form of EdgeParams that every backend computes with; made once
// on the host (edge_plan) so that no backend rounds differently.
struct EdgePlan {
  static constexpr int kBlurBits = 4;  // blurred image in 1/16 grey levels
  static constexpr int kTapBits = 8;   // kernel taps sum to 256
  std::vector<int> taps0, taps1;       // odd-length symmetric Gaussian kernels
  std::int32_t high_sq = 0, low_sq = 0;  // squared thresholds in gradient units
  // Gradient units: central difference of the 1/16-level blur, i.e. 32 per grey level per px.
  static constexpr double kGradientScale = 2 << kBlurBits;
};
EdgePlan edge_plan(const EdgeParams& p);

struct EdgePixel {
  int x = 0, y = 0;      // the pixel that holds the zero crossing
  float sx = 0, sy = 0;  // the crossing itself, to a fraction of a pixel (within 0.71 px of x, y)
  float gx = 0, gy = 0;  // gradient of the finer blur [grey levels / px]
  float magnitude = 0;
};

// An edge whose crossing is at (sx, sy) (hand-made edge maps; by default the pixel centre).
inline EdgePixel edge_pixel(int x, int y, float gx, float gy) {
  return {x, y, static_cast<float>(x), static_cast<float>(y), gx, gy, std::sqrt(gx * gx + gy * gy)};
}

// Where the DoG's zero line passes near a crossing pixel: one Newton step from
// the pixel centre along the DoG's own gradient (central differences), at most
// 0.71 px long, since the crossing lies between the pixel and a 4-neighbour
// nearer to zero than that neighbour. Real-valued: backends agree within float
// rounding, not bit for bit. dog_* are the DoG at the pixel and its 4-neighbours
// (the pixel's own value where a neighbour is outside the image).
inline void subpixel_crossing(int x, int y, std::int32_t dog, std::int32_t left, std::int32_t right, std::int32_t up,
                              std::int32_t down, float& sx, float& sy) {
  const float dx = 0.5f * static_cast<float>(right - left), dy = 0.5f * static_cast<float>(down - up);
  const float g2 = dx * dx + dy * dy;
  float ox = 0.0f, oy = 0.0f;
  if (g2 > 0.0f) {
    const float k = -static_cast<float>(dog) / g2;
    ox = k * dx, oy = k * dy;
    const float len2 = ox * ox + oy * oy;
    if (len2 > 0.5f) {
      const float shrink = 0.70710678f / std::sqrt(len2);
      ox *= shrink, oy *= shrink;
    }
  }
  sx = static_cast<float>(x) + ox, sy = static_cast<float>(y) + oy;
}

struct EdgeMap {
  cv::Mat1b mask;                // 255 on an edge (after hysteresis), 0 elsewhere
  cv::Mat1i index;               // index into `edges` on an edge, -1 elsewhere
  std::vector<EdgePixel> edges;  // in raster order (y, then x)
  int strong = 0;                // how many of them passed the high threshold
};

// Do two gradients point the same way, within an angle (under 90 degrees) whose
// cosine is cos_max? (host-side checks of tracking and propagation; the search
// stage has its own, in fixed float steps.) Squared, with the sign kept: no root.
inline bool gradients_agree(double ax, double ay, double bx, double by, double cos_max) {
  const double dot = ax * bx + ay * by;
  return dot > 0 && dot * dot > cos_max * cos_max * (ax * ax + ay * ay) * (bx * bx + by * by);
}
inline double cos_deg(double degrees) { return std::cos(degrees * 3.14159265358979323846 / 180.0); }

// --- 2. distance -----------------------------------------------------------

struct DistanceField {
  cv::Mat1i squared;  // squared Euclidean distance to the nearest edge pixel (INT32_MAX with no edge)
  cv::Mat1i nearest;  // index (into EdgeMap::edges) of that edge, -1 with no edge
};

// --- 3. search -------------------------------------------------------------

struct SearchParams {
  double max_angle_deg = 45;   // gradient directions within this angle
  double max_magnitude_ratio = 2;  // |g_candidate| / |g_query| within [1/r, r]
};

// A segment of the other view to look for the query edge on:
// points p(t) = origin + t * direction, t in [t_min, t_max], sampled at unit
// steps; the edge pixels it passes are the candidates.
struct SearchRequest {
  float origin_x = 0, origin_y = 0;
  float dir_x = 1, dir_y = 0;  // unit length
  float t_min = 0, t_max = 0;
  float gx = 0, gy = 0;        // the query edge's gradient, as it should look in the other view
};

// Where a candidate edge lies along a request's line: where the line crosses
// the candidate's edge (the line through its subpixel crossing, normal to its
// gradient); where the two run within 60 degrees of parallel that crossing is
// ill-posed and the crossing's projection onto the line stands in.
inline float position_on_segment(const SearchRequest& r, const EdgePixel& c) {
  const float ox = c.sx - r.origin_x, oy = c.sy - r.origin_y;
  const float m = std::sqrt(c.gx * c.gx + c.gy * c.gy);
  const float along = ox * r.dir_x + oy * r.dir_y;
  if (!(m > 0.0f)) return along;
  const float nx = c.gx / m, ny = c.gy / m;
  const float cos = r.dir_x * nx + r.dir_y * ny;
  if (std::abs(cos) < 0.5f) return along;
  return (ox * nx + oy * ny) / cos;
}

struct SearchResult {
  int count = 0;       // candidates that passed every check
  float mean_t = 0;    // their mean position along the segment (position_on_segment)
  float variance = 0;  // the variance of their positions (the matching uncertainty), px^2
};

}  // namespace thinobs
