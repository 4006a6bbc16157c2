#include "tools/io/results.hpp"

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host/report.hpp"
#include "tools/io/edge_list.hpp"
#include "tools/io/pfm.hpp"

namespace thinobs {
namespace fs = std::filesystem;

namespace {
// Every folder the choice writes into, made before any work.
fs::path make_dirs(const fs::path& out, const OutputChoice& c) {
  std::vector<const char*> subs;
  if (c.dense != OutputChoice::Dense::none) subs.insert(subs.end(), {"disparity", "sigma"});
  if (c.obstacle) subs.push_back("obstacle");
  if (c.edges) subs.push_back("edges");
  if (c.overlay) subs.push_back("overlay");
  if (c.cloud) subs.push_back("cloud");
  std::error_code e;
  fs::create_directories(out, e);
  for (const char* sub : subs)
    if (!e) fs::create_directories(out / sub, e);
  if (e) throw InputError::at(out, 0, "cannot create the results folder: " + e.message());
  return out;
}

// A picture not written stops the run: frames.csv must not list a frame whose files are missing.
void write_png(const fs::path& file, const cv::Mat& image) {
  bool written = false;
  try {
    written = cv::imwrite(file.string(), image);
  } catch (const cv::Exception& e) {
    throw InputError::at(file, 0, std::string("cannot write: ") + e.what());
  }
  if (!written) throw InputError::at(file, 0, "cannot write (is the folder writable, the disk full?)");
}
}  // namespace

OutputChoice::Dense parse_dense(const std::string& name) {
  if (name == "all") return OutputChoice::Dense::all;
  if (name == "gt") return OutputChoice::Dense::ground_truth;
  if (name == "none") return OutputChoice::Dense::none;
  throw std::invalid_argument("dense maps: '" + name + "' (expected all, gt or none)");
}

OutputChoice OutputChoice::parse(const std::string& list, Dense dense) {
  OutputChoice c;
  c.obstacle = c.edges = false;
  c.dense = Dense::none;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, comma - start);
    if (name == "obstacle") c.obstacle = true;
    else if (name == "edges") c.edges = true;
    else if (name == "dense") c.dense = dense;
    else if (name == "overlay") c.overlay = true;
    else if (name == "cloud") c.cloud = true;
    else if (!name.empty())
      throw std::invalid_argument("outputs: '" + name + "' (expected obstacle, edges, dense, overlay or cloud)");
    start = comma + 1;
  }
  return c;
}

ResultsWriter::ResultsWriter(const fs::path& out, const OutputChoice& choice)
    : out_(make_dirs(out, choice)),
      choice_(choice),
      frames_(out / "frames.csv",
              "#timestamp [ns],vision_alarm,sonar_alarm,alarm,n_edges,n_obstacle_edges,nearest_obstacle_m,ms,vision_ok") {}

void ResultsWriter::write(const ResultFrame& f, const cv::Mat& disparity, const cv::Mat& sigma, const cv::Mat& obstacle,
                          const cv::Mat& overlay) {
  FrameProducts p;
  p.disparity = disparity, p.sigma = sigma, p.obstacle = obstacle, p.overlay = overlay;
  write(f, p);
}

void ResultsWriter::write(const ResultFrame& f, const FrameProducts& p) {
  // The folders are the choice's (made when the writer was): a product the choice does not name fails, named.
  const ResultFiles files{out_};
  if (!p.disparity.empty()) pfm::write(files.disparity(f.t), p.disparity);
  if (!p.sigma.empty()) pfm::write(files.sigma(f.t), p.sigma);
  if (!p.obstacle.empty()) write_png(files.obstacle(f.t), p.obstacle);
  if (!p.overlay.empty()) write_png(files.overlay(f.t), p.overlay);
  if (p.edges) write_edge_list(files.edges(f.t), f.t, *p.edges, p.disparity_per_inverse_depth);
  if (choice_.cloud) {
    write_ply(files.cloud(f.t), p.cloud_camera);
    if (p.has_world_cloud) {
      std::error_code e;  // only sequences with poses have it
      fs::create_directories(out_ / "cloud_world", e);
      write_ply(files.cloud_world(f.t), p.cloud_world);
    }
  }
  // The row goes last: a frame listed in frames.csv has all its files.
  frames_ << (std::to_string(f.t) + "," + std::to_string(int(f.vision_alarm)) + "," + std::to_string(int(f.sonar_alarm)) +
              "," + std::to_string(int(f.alarm)) + "," + std::to_string(f.n_edges) + "," +
              std::to_string(f.n_obstacle_edges) + "," + csv::Writer::number(f.nearest_obstacle_m) + "," +
              csv::Writer::number(f.ms) + "," + std::to_string(int(f.vision_ok)));
}

void ResultsWriter::write_summary(const nlohmann::json& summary) const {
  const fs::path tmp = out_ / "summary.json.tmp";
  {
    std::ofstream out(tmp);
    out << summary.dump(2) << "\n";
    out.close();
    if (!out) throw InputError::at(tmp, 0, "cannot write (is the folder writable, the disk full?)");
  }
  std::error_code e;
  fs::rename(tmp, out_ / "summary.json", e);  // never a half-written summary
  if (e) throw InputError::at(out_ / "summary.json", 0, "cannot write: " + e.message());
}

nlohmann::json volume_json(const Volume& v, const std::string& source) {
  return {{"source", source}, {"x_min", v.x_min}, {"x_max", v.x_max}, {"y_min", v.y_min},
          {"y_max", v.y_max}, {"z_min", v.z_min}, {"z_max", v.z_max}};
}

cv::Mat draw_overlay(const cv::Mat& left_grey, const cv::Mat& disparity, const cv::Mat& obstacle,
                     const ResultFrame& frame, double max_disparity) {
  cv::Mat bgr;
  cv::cvtColor(left_grey, bgr, cv::COLOR_GRAY2BGR);
  bgr *= 0.6;  // dim the picture so the coloured pixels stand out
  cv::Mat scaled(disparity.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < disparity.rows; ++y)
    for (int x = 0; x < disparity.cols; ++x) {
      const float d = disparity.at<float>(y, x);
      if (std::isfinite(d)) scaled.at<uchar>(y, x) = cv::saturate_cast<uchar>(255.0 * d / max_disparity);
    }
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_JET);
  for (int y = 0; y < disparity.rows; ++y)
    for (int x = 0; x < disparity.cols; ++x) {
      if (!obstacle.empty() && obstacle.at<uchar>(y, x)) bgr.at<cv::Vec3b>(y, x) = {255, 0, 255};
      else if (std::isfinite(disparity.at<float>(y, x))) bgr.at<cv::Vec3b>(y, x) = colour.at<cv::Vec3b>(y, x);
    }
  const double s = std::max(0.8, left_grey.cols / 800.0);
  const auto text = [&](const std::string& t, int row, cv::Scalar c) {
    cv::putText(bgr, t, {8, static_cast<int>((22 + 24 * row) * s)}, cv::FONT_HERSHEY_SIMPLEX, 0.6 * s, c, 2);
  };
  const cv::Scalar red(0, 0, 255), green(0, 200, 0);
  text(std::string("ALARM ") + (frame.alarm ? "ON" : "off"), 0, frame.alarm ? red : green);
  text(std::string("vision ") + (frame.vision_alarm ? "on" : "off") + "  sonar " + (frame.sonar_alarm ? "on" : "off") +
           "  obstacle px " + std::to_string(frame.n_obstacle_edges),
       1, cv::Scalar(255, 255, 255));
  return bgr;
}

}  // namespace thinobs
