// Exact ray intersection with the renderer's primitives: plane, oriented box,
// finite cylinder with caps, sphere.
#include <cmath>

#include "tools/synth/scene.hpp"

namespace thinobs::synth {

using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

bool hit_plane(const Plane& p, const Vector3d& o, const Vector3d& d, double t_min, Hit& best) {
  const double den = p.normal.dot(d);
  if (std::abs(den) < 1e-15) return false;
  const double t = p.normal.dot(p.point - o) / den;
  if (t <= t_min || t >= best.t) return false;
  const Vector3d x = o + t * d - p.point;
  best.t = t;
  best.normal = den < 0 ? p.normal : Vector3d(-p.normal);
  best.uv = Vector2d(x.dot(p.u_axis), x.dot(p.v_axis));
  return true;
}

bool hit_box(const Box& b, const Vector3d& o, const Vector3d& d, double t_min, Hit& best) {
  const Vector3d lo = b.rotation.transpose() * (o - b.centre);
  const Vector3d ld = b.rotation.transpose() * d;
  double t0 = -1e30, t1 = 1e30;
  int axis0 = 0, axis1 = 0;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(ld[a]) < 1e-15) {
      if (std::abs(lo[a]) > b.half[a]) return false;
      continue;
    }
    double ta = (-b.half[a] - lo[a]) / ld[a], tb = (b.half[a] - lo[a]) / ld[a];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) t0 = ta, axis0 = a;
    if (tb < t1) t1 = tb, axis1 = a;
    if (t0 > t1) return false;
  }
  double t = t0;
  int axis = axis0;
  if (t <= t_min) t = t1, axis = axis1;  // ray starts inside the box
  if (t <= t_min || t >= best.t) return false;
  const Vector3d lx = lo + t * ld;
  Vector3d ln = Vector3d::Zero();
  ln[axis] = lx[axis] > 0 ? 1 : -1;
  best.t = t;
  best.normal = b.rotation * ln;
  const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
  best.uv = Vector2d(lx[ua] + b.half[ua], lx[va] + b.half[va]);
  return true;
}

bool hit_cylinder(const Cylinder& c, const Vector3d& o, const Vector3d& d, double t_min, Hit& best) {
  const Vector3d axis_full = c.p1 - c.p0;
  const double len = axis_full.norm();
  const Vector3d a = axis_full / len;
  const Vector3d oc = o - c.p0;
  const double da = d.dot(a), oa = oc.dot(a);
  const Vector3d dp = d - da * a, op = oc - oa * a;  // parts across the axis
  bool found = false;
  const double A = dp.squaredNorm(), B = 2 * dp.dot(op), C = op.squaredNorm() - c.radius * c.radius;
  if (A > 1e-18) {
    const double disc = B * B - 4 * A * C;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      for (double t : {(-B - sq) / (2 * A), (-B + sq) / (2 * A)}) {
        if (t <= t_min || t >= best.t) continue;
        const double s = oa + t * da;
        if (s < 0 || s > len) continue;
        const Vector3d radial = op + t * dp;
        best.t = t;
        best.normal = radial / c.radius;
        // Around-the-axis angle in metres of arc, and the distance along it.
        const Vector3d ref = std::abs(a.z()) < 0.9 ? a.cross(Vector3d::UnitZ()).normalized()
                                                   : a.cross(Vector3d::UnitX()).normalized();
        best.uv = Vector2d(std::atan2(radial.dot(a.cross(ref)), radial.dot(ref)) * c.radius, s);
        found = true;
        break;
      }
    }
  }
  if (std::abs(da) > 1e-15) {  // the two caps
    for (double s_cap : {0.0, len}) {
      const double t = (s_cap - oa) / da;
      if (t <= t_min || t >= best.t) continue;
      const Vector3d radial = op + t * dp;
      if (radial.squaredNorm() > c.radius * c.radius) continue;
      best.t = t;
      best.normal = s_cap == 0.0 ? Vector3d(-a) : a;
      best.uv = Vector2d(radial.norm(), s_cap);
      found = true;
    }
  }
  return found;
}

bool hit_sphere(const Sphere& s, const Vector3d& o, const Vector3d& d, double t_min, Hit& best) {
  const Vector3d oc = o - s.centre;
  const double A = d.squaredNorm(), B = 2 * d.dot(oc), C = oc.squaredNorm() - s.radius * s.radius;
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return false;
  const double sq = std::sqrt(disc);
  for (double t : {(-B - sq) / (2 * A), (-B + sq) / (2 * A)}) {
    if (t <= t_min || t >= best.t) continue;
    const Vector3d n = (oc + t * d) / s.radius;
    best.t = t;
    best.normal = n;
    best.uv = Vector2d(std::atan2(n.y(), n.x()) * s.radius, std::asin(std::clamp(n.z(), -1.0, 1.0)) * s.radius);
    return true;
  }
  return false;
}

}  // namespace

bool Object::intersect(const Vector3d& o, const Vector3d& d, double t_min, Hit& best) const {
  switch (kind) {
    case Kind::plane: return hit_plane(plane, o, d, t_min, best);
    case Kind::box: return hit_box(box, o, d, t_min, best);
    case Kind::cylinder: return hit_cylinder(cylinder, o, d, t_min, best);
    case Kind::sphere: return hit_sphere(sphere, o, d, t_min, best);
  }
  return false;
}

std::optional<Eigen::AlignedBox3d> Object::bounds() const {
  Eigen::AlignedBox3d b;
  switch (kind) {
    case Kind::plane:
      return std::nullopt;
    case Kind::box:
      for (int i = 0; i < 8; ++i) {
        const Vector3d corner((i & 1 ? 1 : -1) * box.half.x(), (i & 2 ? 1 : -1) * box.half.y(),
                              (i & 4 ? 1 : -1) * box.half.z());
        b.extend(box.centre + box.rotation * corner);
      }
      return b;
    case Kind::cylinder: {
      const Vector3d r = Vector3d::Constant(cylinder.radius);
      b.extend(cylinder.p0 - r);
      b.extend(cylinder.p0 + r);
      b.extend(cylinder.p1 - r);
      b.extend(cylinder.p1 + r);
      return b;
    }
    case Kind::sphere:
      b.extend(sphere.centre - Vector3d::Constant(sphere.radius));
      b.extend(sphere.centre + Vector3d::Constant(sphere.radius));
      return b;
  }
  return std::nullopt;
}

}  // namespace thinobs::synth
