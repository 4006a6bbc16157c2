#pragma once
// `thinobs live`: the detector on cameras (or video files) through
// cv::VideoCapture, without ROS: two devices, or one side-by-side stereo
// device, rectified by a calibration file. Prints each frame's alarm state
// and its latency; optionally shows the overlay and writes a results folder.
#include <filesystem>
#include <string>

#include "host/pipeline/detector.hpp"
#include "host/report.hpp"

namespace thinobs::cli {

struct LiveOptions {
  std::string left, right;           // a device number (0, 1, ...) or a file / URL OpenCV opens
  bool side_by_side = false;         // `left` holds both views, left half and right half
  std::filesystem::path calibration; // Kalibr or OpenCV (host/io/calibration.hpp)
  DetectorConfig config;
  bool display = false;              // the overlay in a window, where there is a display
  std::filesystem::path out;         // non-empty: frames.csv, obstacle masks and edge lists here
  double fps = 0;                    // a file's frame rate for its timestamps (0: the file's own)
  int max_frames = 0;                // 0: until the input ends (or Ctrl-C)
};

// Returns the number of frames processed. Throws InputError for inputs that
// cannot be opened or do not match the calibration.
int run_live(const LiveOptions& options, const Reporter& report);

}  // namespace thinobs::cli
