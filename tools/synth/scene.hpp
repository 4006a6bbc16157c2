#pragma once
// A scene for the ray-casting renderer, in the world frame (REP-103: x
// forward along the robot's path, y left, z up, floor at z = 0).
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "tools/synth/texture.hpp"

namespace thinobs::synth {

// What a surface is, for ground truth and for the sonars.
enum class Role : unsigned char {
  none = 0,   // nothing hit
  floor = 1,  // the floor: never an obstacle
  large = 2,  // walls, boxes: sonars see them
  thin = 3,   // a thin obstacle: in the obstacle mask, invisible to sonars
};

struct Plane {  // infinite; texture axes u, v lie in the plane
  Eigen::Vector3d point, normal, u_axis, v_axis;
};
struct Box {  // oriented box: world <- box rotation, half extents
  Eigen::Vector3d centre, half;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};
struct Cylinder {  // finite, with flat caps
  Eigen::Vector3d p0, p1;
  double radius = 0;
};
struct Sphere {  // closes the joints of a chain of cylinders
  Eigen::Vector3d centre;
  double radius = 0;
};

struct Hit {
  double t = 1e30;  // ray parameter; with a camera ray of unit z this is the depth
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  int object = -1;
};

struct Object {
  enum class Kind { plane, box, cylinder, sphere } kind;
  Plane plane;
  Box box;
  Cylinder cylinder;
  Sphere sphere;
  Texture texture;
  Role role = Role::large;

  // Nearest hit with t in (t_min, best.t); updates best and returns true when found.
  bool intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min, Hit& best) const;
  // World-space bounds (planes are unbounded: nullopt).
  std::optional<Eigen::AlignedBox3d> bounds() const;
};

struct Light {
  Eigen::Vector3d direction = Eigen::Vector3d(0.3, 0.2, -1).normalized();  // where the light travels
  double ambient = 0.45, diffuse = 0.55;
  double exposure = 235;  // grey level of a white surface lit head-on
  // Lamps (points, world frame): each adds lamp_power x cos(incidence) / d^2
  // of the light above, d in metres; no shadows.
  std::vector<Eigen::Vector3d> lamps;
  double lamp_power = 0;
};

struct Scene {
  std::string kind;
  std::vector<Object> objects;
  Light light;

  void add_plane(const Plane& p, const Texture& t, Role r);
  void add_box(const Box& b, const Texture& t, Role r = Role::large);
  void add_cylinder(const Cylinder& c, const Texture& t, Role r = Role::thin);
  // A chain of cylinders through the points, with spheres at the inner joints.
  void add_polyline(const std::vector<Eigen::Vector3d>& points, double radius, const Texture& t, Role r = Role::thin);

  // Nearest hit along a ray over the listed objects (all when `candidates` is null).
  bool trace(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, Hit& hit,
             const std::vector<int>* candidates = nullptr, bool skip_thin = false, double t_min = 1e-6) const;
  Role role_of(const Hit& h) const { return h.object < 0 ? Role::none : objects[h.object].role; }
};

}  // namespace thinobs::synth
