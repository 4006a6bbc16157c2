#pragma once
// The scene kinds of the generator: a ground robot driving down a corridor
// towards thin obstacles (or none). Each kind is randomised by the seed.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "host/types.hpp"
#include "tools/synth/scene.hpp"
#include "tools/synth/trajectory.hpp"

namespace thinobs::synth {

enum class Contrast { dark, light, low };

// What a user may pin instead of leaving it to the seed.
struct SceneVariant {
  std::optional<double> speed;         // m/s
  std::optional<double> thickness_mm;  // of the thin obstacles
  std::optional<Contrast> contrast;
  std::optional<double> obstacle_albedo;  // the thin obstacles' albedo (0..1), instead of the contrast's
  // m: the thin obstacles' height above (+) or below (-) the camera's: a
  // cable's middle, a catenary's lowest point, every wire of multi_wire.
  std::optional<double> height_offset_m;
  // m: the thin obstacle's height above (+) or below (-) the camera's: a
  // cable's middle, a catenary's lowest point, the first of several wires.
  // Photographs (image files) to paper the walls, the floor and the boxes
  // with, one picked per surface by the seed; empty: procedural textures.
  std::vector<std::string> photos;
  bool lamps = false;                  // ceiling lamps beside the directional light
  std::vector<MotionEvent> events;     // stops, turns on the spot, reversing (trajectory.hpp)
};

struct SceneSpec {
  Scene scene;
  TrajectoryParams motion;
  int frames = 60;               // at 20 Hz, unless the user asks for another count
  std::string description;       // one line for people
  Eigen::Isometry3d T_body_cam;  // of the left camera (the generator's rig)
};

struct SceneKind {
  std::string name, summary;
};
const std::vector<SceneKind>& scene_kinds();

// Throws std::invalid_argument for an unknown kind.
SceneSpec make_scene(const std::string& kind, std::uint64_t seed, const SceneVariant& variant);


}  // namespace thinobs::synth
