#pragma once
// A frame's edges with depth as a point cloud: binary little-endian PLY, the
// format pcl_viewer, MeshLab, CloudCompare and Open3D all open.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "host/pipeline/detector.hpp"

namespace thinobs {

struct CloudPoint {
  float x = 0, y = 0, z = 0;  // m
  float sigma = 0;            // m: the depth's standard deviation
  std::uint8_t red = 0, green = 0, blue = 0;
  bool obstacle = false;
};

// Edge e (rho > 0) at its subpixel position in the left camera frame, its
// depth's sigma; uncoloured.
CloudPoint edge_point(const DetectedEdge& e, const RectifiedGeometry& g);

// The edges of dense_maps (their disparity sigma at most max_sigma_px) as
// points of the left camera frame; coloured by depth up to far_m (near red,
// far blue, as the overlay), obstacles magenta.
std::vector<CloudPoint> camera_cloud(const FrameResult& r, const RectifiedGeometry& g, float max_sigma_px, double far_m);

// Vertices x y z (float), sigma (float), red green blue and obstacle (uchar).
// Written atomically (a temporary file renamed). Throws InputError naming the file.
void write_ply(const std::filesystem::path& file, const std::vector<CloudPoint>& points);

}  // namespace thinobs
