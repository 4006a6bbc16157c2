#pragma once
// The frames every benchmark runs on: the cable scene rendered at a size.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "tools/synth/render.hpp"

namespace thinobs::bench {

struct Frame {
  cv::Mat1b left, right;
  Eigen::Isometry3d T_world_left = Eigen::Isometry3d::Identity();
};

// A rendered stereo frame of the cable scene at the given size.
Frame render_pair(int w, int h, synth::RenderOptions opt = {});

// A short stereo sequence of the cable scene (8 frames at 20 Hz), rendered once per size.
const std::vector<Frame>& sequence(int w, int h);

}  // namespace thinobs::bench
