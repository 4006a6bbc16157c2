#pragma once
// A frame's edges with depth as a point cloud: binary little-endian PLY, the
// format pcl_viewer, MeshLab, CloudCompare and Open3D all open.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace thinobs {

struct CloudPoint {
  float x = 0, y = 0, z = 0;  // m
  float sigma = 0;            // m: the depth's standard deviation
  std::uint8_t red = 0, green = 0, blue = 0;
  bool obstacle = false;
};

// Vertices x y z (float), sigma (float), red green blue and obstacle (uchar).
// Written atomically (a temporary file renamed). Throws InputError naming the file.
void write_ply(const std::filesystem::path& file, const std::vector<CloudPoint>& points);

}  // namespace thinobs
