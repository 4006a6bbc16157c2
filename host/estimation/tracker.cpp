#include "host/estimation/tracker.hpp"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>

namespace thinobs {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

struct Normal {
  Mat6 H = Mat6::Zero();
  Vec6 b = Vec6::Zero();
  double cost = 0;
  int counted = 0;  // edges in the term
  int matches = 0;
  double sum_sq = 0;
};

// The edge term of the normal equations at pose T for edges [begin, end):
// matches are found anew at every pose. Only the edges that land at least
// a search radius inside the image under the prior count, at every pose:
// one whose match lies beyond the image's border would find a wrong match
// (the texture within the radius) under a pose that pulls it back in, and
// cost less there than unmatched at the true pose. As a robot drives
// forward the floor's edges leave through the bottom; counted, they pulled
// the step short.
void add_edges(const TrackedEdge* begin, const TrackedEdge* end, const EdgeMap& new_edges, const DistanceField& field,
               const RectifiedGeometry& g, const Eigen::Isometry3d& T, const Eigen::Isometry3d& T_prior,
               const TrackerParams& p, Normal& n) {
  const double radius_sq = p.search_radius_px * p.search_radius_px;
  const double cos_max = cos_deg(p.max_angle_deg);
  const auto huber_cost = [&](double r) {
    const double a = std::abs(r);
    return a <= p.huber_px ? 0.5 * r * r : p.huber_px * (a - 0.5 * p.huber_px);
  };
  const double unmatched_cost = huber_cost(p.search_radius_px);  // keeps costs of different match sets comparable
  const int W = field.squared.cols, H = field.squared.rows;
  const double margin = p.search_radius_px;
  for (const TrackedEdge* it = begin; it != end; ++it) {
    const TrackedEdge& e = *it;
    const Eigen::Vector3d m((e.pixel.x() - g.cx) / g.fx, (e.pixel.y() - g.cy) / g.fy, 1.0);
    const Eigen::Vector3d X0 = T_prior.linear() * m / e.depth.rho + T_prior.translation();
    if (X0.z() <= 1e-3) continue;
    const double u0 = g.fx * X0.x() / X0.z() + g.cx, v0 = g.fy * X0.y() / X0.z() + g.cy;
    if (!(u0 >= margin && v0 >= margin && u0 <= W - 1 - margin && v0 <= H - 1 - margin)) continue;
    ++n.counted;
    const Eigen::Vector3d X = T.linear() * m / e.depth.rho + T.translation();
    if (X.z() <= 1e-3) {
      n.cost += unmatched_cost;
      continue;
    }
    const double u = g.fx * X.x() / X.z() + g.cx, v = g.fy * X.y() / X.z() + g.cy;
    const int ix = static_cast<int>(std::lround(u)), iy = static_cast<int>(std::lround(v));
    int j = -1;
    if (ix >= 0 && iy >= 0 && ix < W && iy < H && field.squared(iy, ix) <= radius_sq) j = field.nearest(iy, ix);
    if (j >= 0) {
      const EdgePixel& q = new_edges.edges[j];
      if (!gradients_agree(q.gx, q.gy, e.gradient.x(), e.gradient.y(), cos_max)) j = -1;
    }
    if (j < 0) {
      n.cost += unmatched_cost;
      continue;
    }
    const EdgePixel& q = new_edges.edges[j];
    const Eigen::Vector2d normal = Eigen::Vector2d(q.gx, q.gy).normalized();
    const double r = (Eigen::Vector2d(u, v) - Eigen::Vector2d(q.sx, q.sy)).dot(normal);
    // Jacobian of the projection, and of the point under a left perturbation (dw, dv).
    const Eigen::Matrix<double, 2, 3> Jp = g.projection_jacobian(X);
    Eigen::Matrix<double, 3, 6> Jx;
    Jx << -skew(X), Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, 1, 6> J = normal.transpose() * Jp * Jx;
    // An edge of uncertain depth counts less: its reprojection is uncertain by dp/drho * sigma.
    const Eigen::Vector3d dX = -T.linear() * m / (e.depth.rho * e.depth.rho);
    const double sigma_px = std::abs(normal.dot(Jp * dX)) * std::sqrt(e.depth.variance);
    const double noise = 1.0 / (sigma_px * sigma_px + 1.0);
    const double robust = std::abs(r) <= p.huber_px ? 1.0 : p.huber_px / std::abs(r);
    const double w = noise * robust;
    n.H += w * J.transpose() * J;
    n.b += w * J.transpose() * r;
    n.cost += noise * huber_cost(r);
    if (p.depth_noise_correction) {
      // The corrected score: r^2 less its expected part from the depth's
      // noise, s^2, with s = n Jp t sigma / rho the reprojection's spread (Jp
      // m is -rho Jp t, since Jp X = 0). Relative sigmas are capped at 0.5:
      // the first-order s is no longer the spread beyond, and the term must
      // not outweigh the edge's own.
      const double k = std::min(std::sqrt(e.depth.variance) / e.depth.rho, 0.5);
      const Eigen::Vector3d t = T.translation();
      const double s = k * normal.dot(Jp * t);
      Eigen::Matrix<double, 3, 6> Jt;  // of t under the left perturbation (dw, dv)
      Jt << -skew(t), Eigen::Matrix3d::Identity();
      const Eigen::Matrix<double, 1, 6> Js = k * normal.transpose() * Jp * Jt;
      n.H -= w * Js.transpose() * Js;
      n.b -= w * Js.transpose() * s;
      n.cost -= 0.5 * noise * s * s;
    }
    ++n.matches;
    n.sum_sq += r * r;
  }
}

// The information (inverse covariance) of the prior's translation in the
// camera frame: odometry's along its step and across it.
Eigen::Matrix3d translation_information(const MotionPrior& prior, const TrackerParams& p) {
  const auto info = [](double sigma) { return 1.0 / (sigma * sigma); };
  if (prior.source != MotionPrior::Source::odometry)
    return info(p.guess_translation_sigma) * Eigen::Matrix3d::Identity();
  Eigen::Matrix3d L = info(p.prior_translation_sigma) * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d step = prior.T_new_current.translation();
  // Standing still (under 0.1 mm) has no direction of travel.
  if (step.norm() < 1e-4) return L;
  const Eigen::Vector3d along = step.normalized();
  return L + (info(p.prior_along_track_sigma) - info(p.prior_translation_sigma)) * along * along.transpose();
}

// The normal equations at pose T. The edges are split into a fixed number of
// parts, summed each on its own and then in order: the same sums whatever
// the threads and their number.
Normal linearise(const std::vector<TrackedEdge>& edges, const EdgeMap& new_edges, const DistanceField& field,
                 const RectifiedGeometry& g, const Eigen::Isometry3d& T, const MotionPrior& prior,
                 const TrackerParams& p, LoopThreads threads) {
  constexpr int kParts = 16;
  std::array<Normal, kParts> parts;
  const std::size_t n_edges = edges.size();
  for_each_range(threads, kParts, 0, [&](int begin, int end) {
    for (int k = begin; k < end; ++k)
      add_edges(edges.data() + n_edges * k / kParts, edges.data() + n_edges * (k + 1) / kParts, new_edges, field, g, T,
                prior.T_new_current, p, parts[k]);
  });
  Normal n;
  for (const Normal& part : parts) {
    n.H += part.H, n.b += part.b, n.cost += part.cost;
    n.counted += part.counted, n.matches += part.matches, n.sum_sq += part.sum_sq;
  }
  if (p.effective_edges > 0 && n.counted > p.effective_edges) {
    const double share = static_cast<double>(p.effective_edges) / static_cast<double>(n.counted);
    n.H *= share, n.b *= share, n.cost *= share;
  }
  // Eq. 2's priors, each weighted by its noise.
  const Eigen::Vector3d rw = log_rotation(T.linear() * prior.T_new_current.linear().transpose());
  const Eigen::Vector3d rv = T.translation() - prior.T_new_current.translation();
  using Source = MotionPrior::Source;
  const double sw = prior.source == Source::constant_velocity ? p.guess_rotation_sigma
                    : prior.rotation_sigma > 0                  ? prior.rotation_sigma
                                                                : p.prior_rotation_sigma;
  const double lw = 1.0 / (sw * sw);
  Eigen::Matrix<double, 6, 6> Jprior = Mat6::Zero();
  Jprior.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity();
  Jprior.bottomLeftCorner<3, 3>() = -skew(T.translation());
  Jprior.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity();
  Vec6 rp;
  rp << rw, rv;
  Mat6 lambda = Mat6::Zero();
  lambda.topLeftCorner<3, 3>() = lw * Eigen::Matrix3d::Identity();
  lambda.bottomRightCorner<3, 3>() = translation_information(prior, p);
  n.H += Jprior.transpose() * lambda * Jprior;
  n.b += Jprior.transpose() * lambda * rp;
  n.cost += 0.5 * rp.dot(lambda * rp);
  return n;
}

Eigen::Isometry3d apply(const Eigen::Isometry3d& T, const Vec6& d) {
  const Eigen::Matrix3d dR = exp_rotation(d.head<3>());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = dR * T.linear();
  out.translation() = dR * T.translation() + d.tail<3>();
  return out;
}

}  // namespace

TrackResult track(const std::vector<TrackedEdge>& edges, const EdgeMap& new_edges, const DistanceField& field,
                  const RectifiedGeometry& g, const MotionPrior& prior, const TrackerParams& p, LoopThreads threads) {
  TrackResult result;
  Eigen::Isometry3d T = prior.T_new_current;  // LM starts at the prior (paper Section 3.1.2)
  Normal n = linearise(edges, new_edges, field, g, T, prior, p, threads);
  double mu = 1e-3;
  for (int it = 0; it < p.max_iterations; ++it) {
    result.iterations = it + 1;
    Mat6 A = n.H;
    A.diagonal() *= 1.0 + mu;
    const Vec6 d = A.ldlt().solve(-n.b);
    // Converged: a step of 1e-5 rad / 1e-5 m moves an edge 1 m away by 0.005 px at f = 500.
    if (d.norm() < 1e-5) break;
    const Eigen::Isometry3d T_try = apply(T, d);
    const Normal n_try = linearise(edges, new_edges, field, g, T_try, prior, p, threads);
    if (n_try.cost < n.cost) {
      T = T_try;
      n = n_try;
      mu = std::max(mu / 3.0, 1e-7);
    } else {
      mu *= 4.0;
      if (mu > 1e6) break;
    }
  }
  result.T_new_current = T;
  result.matches = n.matches;
  result.rms_px = n.matches ? std::sqrt(n.sum_sq / n.matches) : 0.0;
  result.covariance = n.H.ldlt().solve(Mat6::Identity());
  result.lost = n.matches < p.min_matches || n.matches < p.min_match_share * static_cast<double>(edges.size());
  return result;
}

}  // namespace thinobs
