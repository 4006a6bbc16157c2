#pragma once
// The results folder of a run (docs/DATA.md "Results of a run"). Every frame
// is written as it comes and frames.csv is flushed per row, so the files
// already written stay valid when a run stops early.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "host/io/csv.hpp"
#include "host/io/sequence.hpp"
#include "host/pipeline/detector.hpp"
#include "host/types.hpp"
#include "tools/io/point_cloud.hpp"

namespace thinobs {

// Which per-frame files a run writes (frames.csv and summary.json always).
struct OutputChoice {
  enum class Dense { all, ground_truth, none };  // the frames that get dense disparity and sigma maps
  bool obstacle = true, edges = true, overlay = false, cloud = false;
  Dense dense = Dense::ground_truth;
  std::filesystem::path video;  // non-empty: the overlays also go into this video (mp4)
  double video_fps = 20;
  bool overlays_drawn() const { return overlay || !video.empty(); }
  // "obstacle,edges,dense,overlay,cloud": the per-frame files named; throws
  // std::invalid_argument naming an unknown one. Dense frames keep `dense`.
  static OutputChoice parse(const std::string& list, Dense dense);
  static OutputChoice all_dense() {  // a dense method's (SGBM's): maps at every frame
    OutputChoice c;
    c.edges = false, c.dense = Dense::all;
    return c;
  }
};
OutputChoice::Dense parse_dense(const std::string& name);  // all, gt, none

// A frame's files; an empty one is not written.
struct FrameProducts {
  cv::Mat disparity, sigma;  // CV_32F, NaN where none
  cv::Mat obstacle;          // CV_8U 0/255
  cv::Mat overlay;           // BGR picture for people
  const std::vector<DetectedEdge>* edges = nullptr;
  double disparity_per_inverse_depth = 0;  // B*f, for the edge list
  std::vector<CloudPoint> cloud_camera, cloud_world;
  bool has_world_cloud = false;  // cloud_world is written (empty or not) where a pose was known
};

class ResultsWriter {
 public:
  // frame_size: the overlays' (for the video; opened here, so that a video
  // that cannot be written stops before any work).
  explicit ResultsWriter(const std::filesystem::path& out, const OutputChoice& choice = OutputChoice::all_dense(),
                         cv::Size frame_size = {});

  void write(const ResultFrame& frame, const FrameProducts& products);
  // A dense method's frame: disparity, sigma, obstacle mask and an optional overlay.
  void write(const ResultFrame& frame, const cv::Mat& disparity, const cv::Mat& sigma, const cv::Mat& obstacle,
             const cv::Mat& overlay);
  void write_summary(const nlohmann::json& summary) const;
  const std::filesystem::path& dir() const { return out_; }
  const OutputChoice& choice() const { return choice_; }

 private:
  std::filesystem::path out_;
  OutputChoice choice_;
  cv::VideoWriter video_;  // before frames_: a video that cannot be opened leaves no frames.csv
  csv::Writer frames_;
};

// The volume S a run used and where it came from, for summary.json.
nlohmann::json volume_json(const Volume& v, const std::string& source);

// Where a run keeps the files of frame t.
struct ResultFiles {
  std::filesystem::path dir;
  std::filesystem::path frames_csv() const { return dir / "frames.csv"; }
  std::filesystem::path disparity(Timestamp t) const { return dir / "disparity" / (std::to_string(t) + ".pfm"); }
  std::filesystem::path sigma(Timestamp t) const { return dir / "sigma" / (std::to_string(t) + ".pfm"); }
  std::filesystem::path obstacle(Timestamp t) const { return dir / "obstacle" / (std::to_string(t) + ".png"); }
  std::filesystem::path overlay(Timestamp t) const { return dir / "overlay" / (std::to_string(t) + ".png"); }
  std::filesystem::path edges(Timestamp t) const { return dir / "edges" / (std::to_string(t) + ".npz"); }
  std::filesystem::path cloud(Timestamp t) const { return dir / "cloud" / (std::to_string(t) + ".ply"); }
  std::filesystem::path cloud_world(Timestamp t) const { return dir / "cloud_world" / (std::to_string(t) + ".ply"); }
};

// A detector's frame as the files hold it: its frames.csv row; the disparity
// and sigma of each edge with a usable depth (its disparity sigma at most
// max_sigma_px, DetectorConfig::output_sigma_px), NaN elsewhere; the mask of its
// obstacle edges.
ResultFrame result_row(const FrameResult& r);
void dense_maps(const FrameResult& r, const RectifiedGeometry& g, float max_sigma_px, cv::Mat& disparity, cv::Mat& sigma);
cv::Mat obstacle_mask(const FrameResult& r, const RectifiedGeometry& g);

// What an overlay's legend needs beside the frame.
struct OverlayLegend {
  double disparity_per_inverse_depth = 0;  // B*f [px m]: the colour bar's metres
  double max_disparity = 0;                // px: the nearest colour (red); 0 is the farthest (blue)
  const SonarRing* ring = nullptr;         // with `sonar`: the ring drawn with its ranges
  const SonarReading* sonar = nullptr;     // the latest reading at the frame's time
};

// A sequence's legend at frame time t: its geometry's B*f, its ring and the latest reading by then.
OverlayLegend overlay_legend(const Sequence& seq, double max_disparity, Timestamp t);

// A picture for people: the left image, reconstructed pixels coloured by
// disparity (near = red, far = blue), obstacle pixels magenta, the alarms
// written on it; a legend with the colour bar in metres and the obstacle
// colour, and the sonar ring seen from above with each sonar's range.
cv::Mat draw_overlay(const cv::Mat& left_grey, const cv::Mat& disparity, const cv::Mat& obstacle,
                     const ResultFrame& frame, const OverlayLegend& legend);

}  // namespace thinobs
