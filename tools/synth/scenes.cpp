#include "tools/synth/scenes.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>

#include "tools/synth/render.hpp"

namespace thinobs::synth {

using Eigen::Vector3d;

namespace {

constexpr double kCameraHeight = 0.30;
constexpr double kCeiling = 2.6;

struct Builder {
  std::mt19937_64 rng;
  SceneVariant variant;
  SceneSpec spec;
  double end_x = 0;          // body x at the last frame
  double cam_end_x = 0;      // left camera x at the last frame
  double width = 2.4;        // corridor
  double wall_albedo = 0.5;  // mean albedo behind the obstacles

  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }
  std::uint64_t seed() { return rng(); }

  double radius() {  // 2 to 15 mm thick
    const double mm = variant.thickness_mm ? *variant.thickness_mm : uniform(2.0, 15.0);
    return mm / 2000.0;
  }

  // One of the photographs, tiled at `metres` per image width.
  Texture photo(double metres) {
    const std::string& file = variant.photos[static_cast<std::size_t>(pick(static_cast<int>(variant.photos.size())))];
    return Texture::from_image(file, metres);
  }

  Texture wall_texture() {
    if (!variant.photos.empty()) {
      const Texture t = photo(uniform(0.8, 1.6));
      wall_albedo = t.mean_albedo();
      return t;
    }
    wall_albedo = uniform(0.4, 0.6);
    switch (pick(3)) {
      case 0: return Texture::noise(wall_albedo, uniform(0.15, 0.3), uniform(0.05, 0.2), seed());
      case 1: return Texture::bricks(wall_albedo, uniform(0.15, 0.25), uniform(0.2, 0.3), seed());
      default: return Texture::stripes(wall_albedo, uniform(0.1, 0.25), uniform(0.1, 0.25), seed());
    }
  }

  // Darker or lighter than the wall behind, sometimes of low contrast.
  Texture obstacle_texture() {
    if (variant.obstacle_albedo) return Texture::noise(*variant.obstacle_albedo, 0.03, 0.02, seed());
    const Contrast c = variant.contrast ? *variant.contrast : static_cast<Contrast>(pick(3));
    double a = 0;
    switch (c) {
      case Contrast::dark: a = uniform(0.08, 0.2); break;
      case Contrast::light: a = uniform(0.82, 0.95); break;
      case Contrast::low: a = wall_albedo + (pick(2) ? 1 : -1) * uniform(0.08, 0.12); break;
    }
    return Texture::noise(a, 0.03, 0.02, seed());
  }

  void motion(double approach_m) {
    TrajectoryParams& m = spec.motion;
    m.speed = variant.speed ? *variant.speed : uniform(0.2, 0.8);
    m.speed_variation = uniform(0.05, 0.15);
    m.turn_amplitude_deg = uniform(1.0, 4.0);
    m.turn_period_s = uniform(3.0, 7.0);
    m.curve_deg_s = uniform(-1.0, 1.0);
    m.vibration_deg = uniform(0.1, 0.35);
    m.vibration_hz = uniform(4.0, 8.0);
    m.bob_m = uniform(0.0005, 0.002);
    m.seed = seed();
    spec.frames = std::clamp(static_cast<int>(std::lround(20.0 * approach_m / m.speed)), 40, 120);
    // The events' time on top: a stop or a turn stands still, reversing also drives the lost way again.
    m.events = variant.events;
    for (const MotionEvent& e : m.events) {
      const double lost = e.duration_s - std::min(e.ramp_s, e.duration_s / 2);
      spec.frames += static_cast<int>(std::lround(20.0 * (e.kind == MotionEvent::Kind::reverse ? 2 : 1) * lost));
    }
  }

  // Builds the path, then the corridor around where it ends.
  void corridor(double end_wall_ahead) {
    spec.motion.duration_s = (spec.frames - 1) / 20.0;
    const Trajectory path(spec.motion);
    end_x = path.T_world_body(spec.motion.duration_s).translation().x();
    cam_end_x = end_x + spec.T_body_cam.translation().x();
    width = uniform(2.0, 3.0);
    Scene& s = spec.scene;
    const Texture walls = wall_texture();
    const Texture floor =
        !variant.photos.empty() ? photo(uniform(1.0, 2.5))
        : pick(2)               ? Texture::noise(uniform(0.3, 0.5), uniform(0.05, 0.12), uniform(0.1, 0.4), seed())
                                : Texture::checker(uniform(0.35, 0.5), uniform(0.03, 0.08), uniform(0.3, 0.6));
    s.add_plane({Vector3d::Zero(), Vector3d::UnitZ(), Vector3d::UnitX(), Vector3d::UnitY()}, floor, Role::floor);
    s.add_plane({Vector3d(0, 0, kCeiling), -Vector3d::UnitZ(), Vector3d::UnitX(), Vector3d::UnitY()},
                Texture::noise(0.75, 0.04, 0.5, seed()), Role::large);
    s.add_plane({Vector3d(0, width / 2, 0), -Vector3d::UnitY(), Vector3d::UnitX(), Vector3d::UnitZ()}, walls, Role::large);
    s.add_plane({Vector3d(0, -width / 2, 0), Vector3d::UnitY(), Vector3d::UnitX(), Vector3d::UnitZ()}, walls, Role::large);
    s.add_plane({Vector3d(cam_end_x + end_wall_ahead, 0, 0), -Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()},
                walls, Role::large);
    s.light.direction = Vector3d(uniform(-0.4, 0.4), uniform(-0.4, 0.4), -1).normalized();
    s.light.ambient = uniform(0.35, 0.5);
    s.light.diffuse = 1.0 - s.light.ambient;
    if (variant.lamps) {  // a row of ceiling lamps down the corridor, 1.5-3 m apart
      const double spacing = uniform(1.5, 3.0), side = uniform(-0.3, 0.3);
      for (double x = -2; x < cam_end_x + end_wall_ahead; x += spacing) s.light.lamps.emplace_back(x, side, kCeiling - 0.05);
      s.light.lamp_power = uniform(0.8, 2.0);
      s.light.ambient *= 0.6, s.light.diffuse *= 0.6;
    }
  }

  // Boxes along the walls, outside the robot's path.
  void side_boxes(int count, double x_from, double x_to) {
    for (int i = 0; i < count; ++i) {
      const double side = pick(2) ? 1 : -1;
      const Vector3d half(uniform(0.15, 0.4), uniform(0.1, 0.25), uniform(0.15, 0.5));
      const double y = side * (width / 2 - half.y() - uniform(0.0, 0.15));
      if (std::abs(y) - half.y() < 0.55) continue;  // keep the path clear
      Box b{Vector3d(uniform(x_from, x_to), y, half.z()), half, Eigen::Matrix3d::Identity()};
      spec.scene.add_box(b, box_texture());
    }
  }

  Texture box_texture() {
    if (!variant.photos.empty()) return photo(uniform(0.3, 0.8));
    return Texture::noise(uniform(0.25, 0.7), uniform(0.1, 0.3), uniform(0.03, 0.1), seed());
  }

  double obstacle_x() { return cam_end_x + uniform(0.5, 0.7); }

  // The common start of an obstacle scene: 1.8 m of approach down a corridor
  // whose end wall is 4-7 m beyond the last frame; returns where the obstacle stands.
  double approach() {
    motion(1.8);
    corridor(uniform(4, 7));
    return obstacle_x();
  }
  double obstacle_height() {
    const double drawn = uniform(-0.15, 0.17);  // drawn either way, so that the rest of the scene stays the same
    return kCameraHeight + (variant.height_offset_m ? *variant.height_offset_m : drawn);
  }
};

Vector3d catenary_point(const Vector3d& a, const Vector3d& b, double sag, double s) {
  // A hanging cable: the chord plus a cosh-shaped sag, zero at both ends.
  const double c = 2.0;  // shape of the cosh; the depth is set by `sag`
  const double shape = (std::cosh(c * (2 * s - 1)) - std::cosh(c)) / (std::cosh(c) - 1.0);
  return a + s * (b - a) + Vector3d(0, 0, sag * shape);
}

using Build = std::function<void(Builder&)>;

const std::map<std::string, Build>& builders() {
  static const std::map<std::string, Build> m = {
      {"cable",
       [](Builder& b) {
         const double x = b.approach(), h = b.obstacle_height(), tilt = b.uniform(-0.06, 0.06);
         b.spec.scene.add_cylinder({Vector3d(x, -b.width / 2, h - tilt), Vector3d(x, b.width / 2, h + tilt), b.radius()},
                                   b.obstacle_texture());
         b.side_boxes(4, 0, x + 3);
         b.spec.description = "a horizontal cable across a corridor";
       }},
      {"catenary",
       [](Builder& b) {
         const double x = b.approach(), sag = b.uniform(0.12, 0.3), low = b.obstacle_height();
         const Vector3d a(x + b.uniform(-0.2, 0.2), -b.width / 2, low + sag), c(x + b.uniform(-0.2, 0.2), b.width / 2, low + sag);
         std::vector<Vector3d> pts;
         for (int i = 0; i <= 32; ++i) pts.push_back(catenary_point(a, c, sag, i / 32.0));
         b.spec.scene.add_polyline(pts, b.radius(), b.obstacle_texture());
         b.side_boxes(4, 0, x + 3);
         b.spec.description = "a sagging cable (catenary) across a corridor";
       }},
      {"pole",
       [](Builder& b) {
         const double x = b.approach(), y = b.uniform(-0.15, 0.15);
         b.spec.scene.add_cylinder({Vector3d(x, y, 0), Vector3d(x, y, kCeiling), b.radius()}, b.obstacle_texture());
         b.side_boxes(4, 0, x + 3);
         b.spec.description = "a thin vertical pole in the robot's path";
       }},
      {"branch",
       [](Builder& b) {
         const double x = b.approach();
         const Texture t = b.obstacle_texture();
         const double r = b.radius();
         // A limb reaching in from one wall, with twigs that fork off it.
         const double side = b.pick(2) ? 1 : -1;
         const Vector3d root(x + b.uniform(-0.1, 0.2), side * b.width / 2, kCameraHeight + b.uniform(0.25, 0.45));
         const Vector3d tip(x + b.uniform(-0.1, 0.1), -side * b.uniform(0.2, 0.4), kCameraHeight + b.uniform(-0.12, 0.05));
         std::vector<Vector3d> limb;
         for (int i = 0; i <= 6; ++i) {
           const double s = i / 6.0;
           limb.push_back(root + s * (tip - root) + Vector3d(b.uniform(-0.02, 0.02), 0, b.uniform(-0.03, 0.03)));
         }
         b.spec.scene.add_polyline(limb, r, t);
         const int twigs = 2 + b.pick(3);
         for (int k = 0; k < twigs; ++k) {
           const Vector3d from = limb[2 + b.pick(4)];
           const Vector3d to = from + Vector3d(b.uniform(-0.15, 0.15), b.uniform(-0.2, 0.2), b.uniform(-0.25, 0.1));
           b.spec.scene.add_polyline({from, 0.5 * (from + to) + Vector3d(0, 0, b.uniform(-0.03, 0.03)), to},
                                     std::max(0.001, r * 0.6), t);
         }
         b.side_boxes(4, 0, x + 3);
         b.spec.description = "a branch of joined cylinders reaching into the path";
       }},
      {"floor_cord",
       [](Builder& b) {
         const double x = b.approach(), r = b.radius();
         // A power cord: on the floor from the right wall, then up to a desk on the left.
         const Vector3d desk_half(0.35, 0.3, 0.38);
         const Vector3d desk_centre(x + 0.25, b.width / 2 - desk_half.y(), desk_half.z());
         b.spec.scene.add_box({desk_centre, desk_half, Eigen::Matrix3d::Identity()},
                              Texture::stripes(b.uniform(0.3, 0.6), 0.15, 0.08, b.seed()));
         const Vector3d top_edge(x + 0.05, desk_centre.y() - desk_half.y(), 2 * desk_half.z() + r);
         std::vector<Vector3d> pts = {Vector3d(x + 0.3, -b.width / 2, r), Vector3d(x + 0.1, -0.5, r),
                                      Vector3d(x, -0.2, r)};
         for (int i = 1; i <= 12; ++i) {  // a gentle sag from the floor up to the desk edge
           const double s = i / 12.0;
           pts.push_back(Vector3d(x + s * (top_edge.x() - x), -0.2 + s * (top_edge.y() + 0.2),
                                  r + (top_edge.z() - r) * std::pow(s, 1.6)));
         }
         b.spec.scene.add_polyline(pts, r, b.obstacle_texture());
         b.side_boxes(3, 0, x - 0.5);
         b.spec.description = "a power cord lying on the floor and rising to a desk";
       }},
      {"multi_wire",
       [](Builder& b) {
         b.motion(2.2);
         b.corridor(b.uniform(3.5, 5));
         double x = b.obstacle_x();
         const int n = 3 + b.pick(2);
         for (int i = 0; i < n; ++i) {
           const double h = b.obstacle_height(), tilt = b.uniform(-0.15, 0.15);
           b.spec.scene.add_cylinder({Vector3d(x, -b.width / 2, h - tilt), Vector3d(x + b.uniform(-0.3, 0.3), b.width / 2, h + tilt),
                                      b.radius()},
                                     b.obstacle_texture());
           x += b.uniform(0.4, 0.9);
         }
         // Clutter behind: shelves and boxes of all sizes.
         for (int i = 0; i < 14; ++i) {
           const Vector3d half(b.uniform(0.05, 0.3), b.uniform(0.05, 0.3), b.uniform(0.05, 0.4));
           Box box{Vector3d(x + b.uniform(0.3, 2.0), b.uniform(-b.width / 2, b.width / 2), half.z() + b.uniform(0, 0.8)), half,
                   Eigen::AngleAxisd(b.uniform(-0.6, 0.6), Vector3d::UnitZ()).toRotationMatrix()};
           b.spec.scene.add_box(box, b.variant.photos.empty() ? Texture::noise(b.uniform(0.15, 0.85), b.uniform(0.1, 0.35),
                                                                               b.uniform(0.02, 0.1), b.seed())
                                                              : b.photo(b.uniform(0.2, 0.6)));
         }
         b.spec.description = "several wires at different depths before a cluttered background";
       }},
      {"fence",
       [](Builder& b) {
         const double x = b.approach(), r = b.radius(), spacing = b.uniform(0.08, 0.16);
         const double top = b.uniform(0.7, 1.0), half = b.uniform(0.5, 0.9), centre = b.uniform(-0.2, 0.2);
         const Texture t = b.obstacle_texture();
         // Bars of equal thickness at equal spacing: every bar matches every other.
         for (double y = centre - half; y <= centre + half; y += spacing)
           b.spec.scene.add_cylinder({Vector3d(x, y, 0), Vector3d(x, y, top), r}, t);
         b.spec.scene.add_cylinder({Vector3d(x, centre - half, top), Vector3d(x, centre + half, top), r * 1.5}, t);
         b.spec.scene.add_cylinder({Vector3d(x, centre - half, 0.1), Vector3d(x, centre + half, 0.1), r * 1.5}, t);
         b.side_boxes(4, 0, x + 3);
         b.spec.description = "a fence of thin vertical bars at equal spacing across the path";
       }},
      {"corridor",
       [](Builder& b) {
         b.motion(1.8);
         b.corridor(b.uniform(4.5, 7));
         b.side_boxes(8, 0, b.cam_end_x + 4);
         b.spec.description = "a corridor with no thin obstacle (false alarms)";
       }},
      {"white_wall",
       [](Builder& b) {
         b.motion(1.8);
         const double ahead = b.uniform(0.5, 0.7);
         b.corridor(ahead);
         // Paint every wall and the end wall plain white: no texture for vision to see.
         for (auto& o : b.spec.scene.objects)
           if (o.role == Role::large) o.texture = Texture::uniform(0.85);
         b.spec.description = "a large textureless white wall ahead (only the sonars can see it)";
       }},
  };
  return m;
}

}  // namespace

const std::vector<SceneKind>& scene_kinds() {
  static const std::vector<SceneKind> kinds = [] {
    std::vector<SceneKind> k;
    for (const auto& [name, build] : builders()) {
      Builder b{std::mt19937_64(1), {}, {}};
      b.spec.T_body_cam = CameraRig::ground_robot(640, 480).T_body_left;
      build(b);
      k.push_back({name, b.spec.description});
    }
    return k;
  }();
  return kinds;
}

SceneSpec make_scene(const std::string& kind, std::uint64_t seed, const SceneVariant& variant) {
  const auto it = builders().find(kind);
  if (it == builders().end()) throw std::invalid_argument("unknown scene kind '" + kind + "' (see synth --list)");
  std::uint64_t name_hash = 1469598103934665603ULL;  // FNV-1a: the same on every platform
  for (const char ch : kind) name_hash = (name_hash ^ static_cast<unsigned char>(ch)) * 1099511628211ULL;
  Builder b{std::mt19937_64(seed * 0x9e3779b97f4a7c15ULL + name_hash), variant, {}};
  b.spec.T_body_cam = CameraRig::ground_robot(640, 480, kCameraHeight).T_body_left;
  it->second(b);
  b.spec.scene.kind = kind;
  return b.spec;
}


}  // namespace thinobs::synth
