#pragma once
// A frame's edges as a results folder keeps them (docs/DATA.md, "Edge
// list"): a NumPy .npz archive, one deflated column per quantity, so that
// `numpy.load` reads it in one call and any zip tool lists it. Columns, not
// rows: each compresses on its own (the sorted rows' y almost to nothing).
// Inverse depths are float16 (a relative step of 1/2048, below any edge's
// sigma); sigmas keep 5 mantissa bits (3 % steps: a sigma's own precision
// is coarser), so that a 640x480 frame's 24,000 edges take about 90 KB.
#include <filesystem>
#include <vector>

#include "host/pipeline/detector.hpp"

namespace thinobs {

struct EdgeRecord {
  int x = 0, y = 0;
  float inverse_depth = 0;  // 1/m; 0: none yet
  float sigma = 0;          // 1/m, its standard deviation
  int frames = 0;           // frames matched, 255 standing for 255 or more
  bool obstacle = false;
};

struct EdgeList {
  Timestamp t = 0;
  double disparity_per_inverse_depth = 0;  // B*f [px m]: disparity = inverse_depth * this
  std::vector<EdgeRecord> edges;
};

// Writes atomically (a temporary file renamed): a listed frame's archive is whole.
void write_edge_list(const std::filesystem::path& file, Timestamp t, const std::vector<DetectedEdge>& edges,
                     double disparity_per_inverse_depth);
// Reads and checks one (every column present, typed and of one length); throws InputError naming the file.
EdgeList read_edge_list(const std::filesystem::path& file);

}  // namespace thinobs
