#include "bench/frames.hpp"

#include <map>

#include "tools/synth/scenes.hpp"
#include "tools/synth/sequence_writer.hpp"
#include "tools/synth/trajectory.hpp"

namespace thinobs::bench {

Frame render_pair(int w, int h, synth::RenderOptions opt) {
  const synth::SceneSpec spec = synth::make_scene("cable", 3, {});
  const synth::Trajectory path(spec.motion);
  const auto rig = synth::CameraRig::ground_robot(w, h);
  const double t = 1.0;
  const auto left = synth::render_view(spec.scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_left; }, t,
                                       opt, false);
  const auto right = synth::render_view(spec.scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_right(); },
                                        t, opt, false);
  return {synth::expose(left.radiance, 1.0, synth::Imaging{}, 1), synth::expose(right.radiance, 1.03, synth::Imaging{}, 2)};
}

const std::vector<Frame>& sequence(int w, int h) {
  static std::map<std::pair<int, int>, std::vector<Frame>> cache;
  auto& frames = cache[{w, h}];
  if (frames.empty()) {
    const synth::SceneSpec spec = synth::make_scene("cable", 3, {});
    const synth::Trajectory path(spec.motion);
    const auto rig = synth::CameraRig::ground_robot(w, h);
    for (int i = 0; i < 8; ++i) {
      const double t = 1.0 + i / 20.0;
      const auto l = synth::render_view(spec.scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_left; }, t, {}, false);
      const auto r = synth::render_view(spec.scene, rig, [&](double s) { return path.T_world_body(s) * rig.T_body_right(); }, t, {}, false);
      frames.push_back({synth::expose(l.radiance, 1.6, synth::Imaging{}, 2 * i), synth::expose(r.radiance, 1.6 * 1.03, synth::Imaging{}, 2 * i + 1),
                        path.T_world_body(t) * rig.T_body_left});
    }
  }
  return frames;
}

}  // namespace thinobs::bench
