#include "tools/synth/render.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>

namespace thinobs::synth {

using Eigen::Vector3d;

CameraRig CameraRig::ground_robot(int width, int height, double camera_height) {
  CameraRig r;
  r.width = width;
  r.height = height;
  r.f = 500.0 * width / 640.0;
  r.cx = (width - 1) / 2.0;
  r.cy = (height - 1) / 2.0;
  // Camera axes (x right, y down, z forward) in the body frame (x forward, y left, z up).
  Eigen::Matrix3d R;
  R.col(0) = Vector3d(0, -1, 0);
  R.col(1) = Vector3d(0, 0, -1);
  R.col(2) = Vector3d(1, 0, 0);
  r.T_body_left.linear() = R;
  r.T_body_left.translation() = Vector3d(0.10, r.baseline / 2, camera_height);
  return r;
}

Eigen::Isometry3d CameraRig::T_body_right() const {
  return T_body_left * Eigen::Translation3d(baseline, 0, 0);
}

RectifiedGeometry CameraRig::geometry() const {
  RectifiedGeometry g;
  g.width = width, g.height = height, g.fx = g.fy = f, g.cx = cx, g.cy = cy, g.baseline = baseline;
  g.T_B_C = T_body_left;
  return g;
}

namespace {

constexpr int kTile = 16;

struct Pose {
  Eigen::Matrix3d R;  // world <- camera
  Vector3d origin;
};

// Shortest distance between the ray o + s d (s > 0) and a thin object, and the ray's depth there.
double distance_to_thin(const Object& obj, const Vector3d& o, const Vector3d& d, double& depth) {
  if (obj.kind == Object::Kind::sphere) {
    const double s = std::max(0.0, (obj.sphere.centre - o).dot(d) / d.squaredNorm());
    depth = s;
    return (o + s * d - obj.sphere.centre).norm() - obj.sphere.radius;
  }
  const Vector3d& p0 = obj.cylinder.p0;
  const Vector3d e = obj.cylinder.p1 - p0;
  const Vector3d w = o - p0;
  const double a = d.dot(d), b = d.dot(e), c = e.dot(e), dd = d.dot(w), ee = e.dot(w);
  const double den = a * c - b * b;
  double u = den > 1e-18 ? (a * ee - b * dd) / den : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  const double s = std::max(0.0, (b * u - dd) / a);
  depth = s;
  return (o + s * d - (p0 + u * e)).norm() - obj.cylinder.radius;
}

}  // namespace

ViewRender render_view(const Scene& scene, const CameraRig& rig,
                       const std::function<Eigen::Isometry3d(double)>& world_from_camera, double t_frame,
                       const RenderOptions& opt, bool ground_truth) {
  const int W = rig.width, H = rig.height;
  // Poses across the exposure (one without motion blur); sample k uses pose k % n.
  std::vector<Pose> poses;
  const int n_poses = opt.motion_blur ? 7 : 1;
  for (int k = 0; k < n_poses; ++k) {
    const double t = n_poses == 1 ? t_frame : t_frame + opt.exposure_s * (k / double(n_poses - 1) - 0.5);
    const Eigen::Isometry3d T = world_from_camera(t);
    poses.push_back({T.linear(), T.translation()});
  }
  const Pose& centre_pose = poses[n_poses / 2];

  // Which bounded objects can appear in which 16x16 tile: project their boxes.
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  std::vector<std::vector<int>> tile_objects(tiles_x * tiles_y);
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    const auto box = scene.objects[i].bounds();
    int x0 = 0, y0 = 0, x1 = W - 1, y1 = H - 1;
    if (box) {
      double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
      bool behind = false;
      for (const Pose& p : {poses.front(), poses.back()})
        for (int c = 0; c < 8; ++c) {
          const Vector3d corner = box->corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
          const Vector3d q = p.R.transpose() * (corner - p.origin);
          if (q.z() < 0.02) {
            behind = true;
            continue;
          }
          const double u = rig.cx + rig.f * q.x() / q.z(), v = rig.cy + rig.f * q.y() / q.z();
          u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
        }
      if (!behind) {
        if (u1 < -2 || v1 < -2 || u0 > W + 1 || v0 > H + 1) continue;  // out of view
        x0 = std::max(0, static_cast<int>(u0) - 2), x1 = std::min(W - 1, static_cast<int>(u1) + 2);
        y0 = std::max(0, static_cast<int>(v0) - 2), y1 = std::min(H - 1, static_cast<int>(v1) + 2);
      }
    }
    for (int ty = y0 / kTile; ty <= y1 / kTile; ++ty)
      for (int tx = x0 / kTile; tx <= x1 / kTile; ++tx) tile_objects[ty * tiles_x + tx].push_back(i);
  }

  ViewRender out;
  out.radiance.create(H, W);
  if (ground_truth) {
    out.thin_coverage.create(H, W);
    out.depth.create(H, W);
    out.role.create(H, W);
  }
  const Light& light = scene.light;

  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y)
      for (int x = 0; x < W; ++x) {
        const std::vector<int>& cand = tile_objects[(y / kTile) * tiles_x + x / kTile];
        const Vector3d centre_dir_cam((x - rig.cx) / rig.f, (y - rig.cy) / rig.f, 1.0);
        const Vector3d centre_dir = centre_pose.R * centre_dir_cam;

        // Supersample more where a thin obstacle passes within about a pixel.
        bool near_thin = false;
        for (int i : cand) {
          const Object& o = scene.objects[i];
          if (o.role != Role::thin) continue;
          double depth = 0;
          const double dist = distance_to_thin(o, centre_pose.origin, centre_dir, depth);
          const double footprint = depth / rig.f * (opt.motion_blur ? 4.0 : 1.5);
          if (dist < footprint) {
            near_thin = true;
            break;
          }
        }
        const int n = near_thin ? opt.thin_samples : opt.base_samples;
        double sum = 0, thin_depth = 0;
        int thin_hits = 0;
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx) {
            const Pose& p = poses[(sy * n + sx) % n_poses];
            double jx = 0.5, jy = 0.5;
            if (opt.jitter) {
              const std::uint64_t cell = static_cast<std::uint64_t>(y) * W + x;
              jx = hash01(cell, sy * n + sx, 11), jy = hash01(cell, sy * n + sx, 12);
            }
            const Vector3d dir = p.R * Vector3d((x + (sx + jx) / n - 0.5 - rig.cx) / rig.f,
                                                (y + (sy + jy) / n - 0.5 - rig.cy) / rig.f, 1.0);
            Hit hit;
            if (!scene.trace(p.origin, dir, hit, &cand)) continue;  // nothing: black
            const Object& o = scene.objects[hit.object];
            Vector3d nrm = hit.normal;
            if (nrm.dot(dir) > 0) nrm = -nrm;
            const double lambert = std::max(0.0, -nrm.dot(light.direction));
            double irradiance = light.ambient + light.diffuse * lambert;
            if (!light.lamps.empty()) {
              const Vector3d at = p.origin + hit.t * dir;
              for (const Vector3d& lamp : light.lamps) {
                const Vector3d to = lamp - at;
                const double d2 = to.squaredNorm();
                irradiance += light.lamp_power * std::max(0.0, nrm.dot(to)) / (d2 * std::sqrt(d2));
              }
            }
            sum += light.exposure * o.texture.albedo(hit.uv) * irradiance;
            if (o.role == Role::thin) {
              ++thin_hits;
              thin_depth += hit.t;
            }
          }
        out.radiance(y, x) = static_cast<float>(sum / (n * n));
        if (!ground_truth) continue;
        const float coverage = static_cast<float>(thin_hits) / static_cast<float>(n * n);
        out.thin_coverage(y, x) = coverage;
        if (coverage >= kMaskCoverage) {
          out.depth(y, x) = static_cast<float>(thin_depth / thin_hits);
          out.role(y, x) = static_cast<unsigned char>(Role::thin);
        } else {
          Hit behind;
          const bool any = scene.trace(centre_pose.origin, centre_dir, behind, &cand, /*skip_thin=*/true);
          out.depth(y, x) = any ? static_cast<float>(behind.t) : 0.0f;
          out.role(y, x) = static_cast<unsigned char>(any ? scene.role_of(behind) : Role::none);
        }
      }
  });
  return out;
}

}  // namespace thinobs::synth
