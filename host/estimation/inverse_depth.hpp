#pragma once
// The inverse depth of an edge as a Gaussian (rho [1/m], variance), carried
// from frame to frame (propagation with the motion) and fused with new
// observations (a scalar EKF), as in REBVO and the paper (Sections 3.1.2, 3.2).
#include <Eigen/Geometry>

#include "host/types.hpp"

namespace thinobs {

struct InverseDepth {
  double rho = 0;       // 1 / depth [1/m]
  double variance = 0;  // of rho [1/m^2]
};

// Bounds of rho: 5 cm to 1 km.
constexpr double kMinInverseDepth = 1e-3, kMaxInverseDepth = 20;

struct Propagated {
  bool valid = false;       // false when the point falls behind the new camera
  Eigen::Vector2d pixel;    // where the edge lands in the new frame
  InverseDepth estimate;
};

// Moves an edge at `pixel` with inverse depth `d` by p_new = T * p_current.
// Variance: the first-order propagation of rho through the motion, plus
// `process_sigma`^2 for what the motion model leaves out.
Propagated propagate(const Eigen::Vector2d& pixel, const InverseDepth& d, const Eigen::Isometry3d& T_new_current,
                     const RectifiedGeometry& g, double process_sigma);

// px^2: how far across an edge (unit normal `normal`) the point X = a + rho b
// of another view lands from where it would, when the translation b between
// the views is known to covariance `b_covariance`: rho dpi/dX db, first order.
// A near point, far from the image centre, moves most.
double landing_variance_px2(const Eigen::Vector3d& X, double rho, const Eigen::Vector2d& normal,
                            const Eigen::Matrix3d& b_covariance, const RectifiedGeometry& g);

// px^2: the same for a rotation between the views known to covariance
// `rotation_covariance` (rad^2): a rotation dtheta moves X by dtheta x X.
double rotation_landing_variance_px2(const Eigen::Vector3d& X, const Eigen::Vector2d& normal,
                                     const Eigen::Matrix3d& rotation_covariance, const RectifiedGeometry& g);

// The Kalman update of a scalar state with a direct measurement of it.
InverseDepth fuse(const InverseDepth& prior, double measurement, double measurement_variance);

// Stereo: rho = u / (B f) and sigma_u = B f sigma (paper Section 3.2).
inline double disparity_of(double rho, const RectifiedGeometry& g) { return rho * g.disparity_scale(); }
inline double inverse_depth_of(double disparity, const RectifiedGeometry& g) { return disparity / g.disparity_scale(); }

}  // namespace thinobs
