#pragma once
// The results folder of a run (DATA.md "Results of a run"). Every frame is
// written as it comes and frames.csv is flushed per row, so the files already
// written stay valid when a run stops early.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "host/io/csv.hpp"
#include "host/types.hpp"

namespace thinobs {

class ResultsWriter {
 public:
  explicit ResultsWriter(const std::filesystem::path& out);

  // disparity, sigma: CV_32F, NaN where none; obstacle: CV_8U 0/255;
  // overlay: BGR picture for people, or empty to write none.
  void write(const ResultFrame& frame, const cv::Mat& disparity, const cv::Mat& sigma, const cv::Mat& obstacle,
             const cv::Mat& overlay);
  void write_summary(const nlohmann::json& summary) const;
  const std::filesystem::path& dir() const { return out_; }

 private:
  std::filesystem::path out_;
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
};

// A picture for people: the left image, reconstructed pixels coloured by
// disparity (near = red, far = blue), obstacle pixels magenta, the alarms written on it.
cv::Mat draw_overlay(const cv::Mat& left_grey, const cv::Mat& disparity, const cv::Mat& obstacle,
                     const ResultFrame& frame, double max_disparity);

}  // namespace thinobs
