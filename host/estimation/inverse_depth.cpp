#include "host/estimation/inverse_depth.hpp"

#include <algorithm>

namespace thinobs {

Propagated propagate(const Eigen::Vector2d& pixel, const InverseDepth& d, const Eigen::Isometry3d& T,
                     const RectifiedGeometry& g, double process_sigma) {
  Propagated out;
  const Eigen::Vector3d ray((pixel.x() - g.cx) / g.fx, (pixel.y() - g.cy) / g.fy, 1.0);
  const Eigen::Vector3d rotated = T.linear() * ray;           // R m
  const Eigen::Vector3d v = T.translation();
  const double denom = rotated.z() + d.rho * v.z();           // rho' = rho / (R m . z + rho v_z)
  if (!(denom > 1e-9) || !(d.rho > 0)) return out;
  const Eigen::Vector3d p = rotated / d.rho + v;               // the point in the new frame
  out.pixel = Eigen::Vector2d(g.fx * p.x() / p.z() + g.cx, g.fy * p.y() / p.z() + g.cy);
  const double rho = d.rho / denom;
  const double jacobian = rotated.z() / (denom * denom);       // d rho' / d rho
  out.estimate.rho = std::clamp(rho, kMinInverseDepth, kMaxInverseDepth);
  out.estimate.variance = jacobian * jacobian * d.variance + process_sigma * process_sigma;
  out.valid = true;
  return out;
}

double landing_variance_px2(const Eigen::Vector3d& X, double rho, const Eigen::Vector2d& normal,
                            const Eigen::Matrix3d& b_covariance, const RectifiedGeometry& g) {
  const Eigen::Vector3d j = g.projection_jacobian(X).transpose() * normal;
  return rho * rho * j.dot(b_covariance * j);
}

double rotation_landing_variance_px2(const Eigen::Vector3d& X, const Eigen::Vector2d& normal,
                                     const Eigen::Matrix3d& rotation_covariance, const RectifiedGeometry& g) {
  const Eigen::Vector3d j = g.projection_jacobian(X).transpose() * normal;
  const Eigen::Vector3d k = X.cross(j);  // d(normal px) / d(dtheta): j . (dtheta x X) = dtheta . (X x j)
  return k.dot(rotation_covariance * k);
}

InverseDepth fuse(const InverseDepth& prior, double measurement, double measurement_variance) {
  const double gain = prior.variance / (prior.variance + measurement_variance);
  InverseDepth post;
  post.rho = std::clamp(prior.rho + gain * (measurement - prior.rho), kMinInverseDepth, kMaxInverseDepth);
  post.variance = (1 - gain) * prior.variance;
  return post;
}

}  // namespace thinobs
