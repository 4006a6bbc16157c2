#pragma once
// Ray-cast rendering of one camera view with supersampling: 3x3 samples per
// pixel, 8x8 near thin obstacles so that a sub-pixel wire shows as a faint
// line, and the ground truth of the view (thin-obstacle coverage, depth).
#include <Eigen/Geometry>
#include <functional>
#include <opencv2/core.hpp>

#include "host/types.hpp"
#include "tools/synth/scene.hpp"

namespace thinobs::synth {

// A rectified stereo pair on a ground robot: both cameras look along the
// body's x axis, the right one `baseline` metres to the right of the left.
struct CameraRig {
  int width = 640, height = 480;
  double f = 500, cx = 319.5, cy = 239.5;
  double baseline = 0.12;
  Eigen::Isometry3d T_body_left = Eigen::Isometry3d::Identity();

  // fx = 500 at 640 wide (the same field of view at every width), camera
  // `height` metres above the floor.
  static CameraRig ground_robot(int width, int height, double camera_height = 0.30);
  Eigen::Isometry3d T_body_right() const;
  // What the sequence reader gives for this rig (it is already rectified).
  RectifiedGeometry geometry() const;
};

struct RenderOptions {
  int base_samples = 3;   // per pixel and axis
  int thin_samples = 8;   // per axis in pixels that a thin obstacle comes near
  bool motion_blur = false;
  double exposure_s = 0.012;
  // Sample positions jittered inside their cells of the n x n grid (a fixed
  // pattern per pixel) rather than at the cells' centres: another renderer's
  // anti-aliasing.
  bool jitter = false;
};

struct ViewRender {
  cv::Mat1f radiance;       // noiseless grey level, 0..255
  cv::Mat1f thin_coverage;  // share of the pixel's samples that hit a thin obstacle
  cv::Mat1f depth;          // camera z [m]: the thin obstacle where coverage >= 0.25, else what lies behind it; 0 = nothing
  cv::Mat1b role;           // Role of the surface `depth` belongs to
};

// world_from_camera(t): the camera's pose at time t (seconds); the frame is
// exposed around t_frame. Ground truth is filled only when asked.
ViewRender render_view(const Scene& scene, const CameraRig& rig,
                       const std::function<Eigen::Isometry3d(double)>& world_from_camera, double t_frame,
                       const RenderOptions& options, bool ground_truth);

constexpr float kMaskCoverage = 0.25f;  // a mask pixel is at least a quarter covered

}  // namespace thinobs::synth
