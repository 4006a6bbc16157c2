#include "tools/synth/scene.hpp"

namespace thinobs::synth {

void Scene::add_plane(const Plane& p, const Texture& t, Role r) {
  Object o{Object::Kind::plane, p, {}, {}, {}, t, r};
  o.plane.normal.normalize();
  objects.push_back(o);
}

void Scene::add_box(const Box& b, const Texture& t, Role r) { objects.push_back({Object::Kind::box, {}, b, {}, {}, t, r}); }

void Scene::add_cylinder(const Cylinder& c, const Texture& t, Role r) {
  objects.push_back({Object::Kind::cylinder, {}, {}, c, {}, t, r});
}

void Scene::add_polyline(const std::vector<Eigen::Vector3d>& points, double radius, const Texture& t, Role r) {
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    add_cylinder({points[i], points[i + 1], radius}, t, r);
    if (i > 0) objects.push_back({Object::Kind::sphere, {}, {}, {}, Sphere{points[i], radius}, t, r});
  }
}

bool Scene::trace(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, Hit& hit,
                  const std::vector<int>* candidates, bool skip_thin, double t_min) const {
  bool found = false;
  const auto visit = [&](int i) {
    const Object& o = objects[i];
    if (skip_thin && o.role == Role::thin) return;
    if (o.intersect(origin, dir, t_min, hit)) {
      hit.object = i;
      found = true;
    }
  };
  if (candidates)
    for (int i : *candidates) visit(i);
  else
    for (int i = 0; i < static_cast<int>(objects.size()); ++i) visit(i);
  return found;
}

}  // namespace thinobs::synth
