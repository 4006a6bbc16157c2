#include "tools/io/results.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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

// MPEG-4 part 2 through FFmpeg: OpenCV's FFmpeg backend writes it without further codecs.
cv::VideoWriter open_video(const OutputChoice& choice, cv::Size frame_size) {
  cv::VideoWriter video;
  if (choice.video.empty()) return video;
  bool opened = false;
  try {
    opened = video.open(choice.video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), choice.video_fps,
                        frame_size);
  } catch (const cv::Exception& e) {
    throw InputError::at(choice.video, 0, std::string("cannot write the video: ") + e.what());
  }
  if (!opened) throw InputError::at(choice.video, 0, "cannot write the video (a writable folder, an .mp4 name, OpenCV with FFmpeg?)");
  return video;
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

ResultsWriter::ResultsWriter(const fs::path& out, const OutputChoice& choice, cv::Size frame_size)
    : out_(make_dirs(out, choice)),
      choice_(choice),
      video_(open_video(choice, frame_size)),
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
  if (!p.overlay.empty() && choice_.overlay) write_png(files.overlay(f.t), p.overlay);
  if (!p.overlay.empty() && video_.isOpened()) video_.write(p.overlay);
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

namespace {

// The colour bar: disparity from 0 (far, blue) to max_disparity (near, red),
// ticks at depths in metres.
void draw_colour_bar(cv::Mat& bgr, const OverlayLegend& legend, double s) {
  const int w = static_cast<int>(220 * s), h = static_cast<int>(12 * s);
  const cv::Point origin(static_cast<int>(8 * s), bgr.rows - static_cast<int>(30 * s));
  cv::Mat ramp(1, w, CV_8U);
  for (int x = 0; x < w; ++x) ramp.at<uchar>(0, x) = cv::saturate_cast<uchar>(255.0 * x / (w - 1));
  cv::Mat colours;
  cv::applyColorMap(ramp, colours, cv::COLORMAP_JET);
  cv::resize(colours, colours, {w, h}, 0, 0, cv::INTER_NEAREST);
  colours.copyTo(bgr(cv::Rect(origin, colours.size())));
  const double near_m = legend.disparity_per_inverse_depth / legend.max_disparity;
  const cv::Scalar white(255, 255, 255);
  for (const double m : {near_m, 2 * near_m, 4 * near_m, 8 * near_m}) {  // disparity halves as the depth doubles
    const int x = origin.x + static_cast<int>(std::lround((w - 1) * near_m / m));
    cv::line(bgr, {x, origin.y - 2}, {x, origin.y + h + 2}, white, 1);
    char label[16];
    std::snprintf(label, sizeof label, "%.2g", m);
    cv::putText(bgr, label, {x - static_cast<int>(8 * s), origin.y + h + static_cast<int>(14 * s)}, cv::FONT_HERSHEY_SIMPLEX,
                0.4 * s, white, 1);
  }
  cv::putText(bgr, "depth [m]", {origin.x + w + static_cast<int>(6 * s), origin.y + h}, cv::FONT_HERSHEY_SIMPLEX, 0.45 * s, white, 1);
  const cv::Point swatch(origin.x, origin.y - static_cast<int>(22 * s));
  cv::rectangle(bgr, cv::Rect(swatch, cv::Size(h, h)), cv::Scalar(255, 0, 255), cv::FILLED);
  cv::putText(bgr, "obstacle", {swatch.x + h + static_cast<int>(6 * s), swatch.y + h}, cv::FONT_HERSHEY_SIMPLEX, 0.45 * s, white, 1);
}

// The ring from above, the robot's front up: each sonar's beam as long as
// its range (to max_range at the circle), red within the alarm.
void draw_sonar_ring(cv::Mat& bgr, const SonarRing& ring, const SonarReading& reading, bool alarm, double s) {
  const int r = static_cast<int>(40 * s);
  const cv::Point centre(bgr.cols - r - static_cast<int>(10 * s), r + static_cast<int>(10 * s));
  const cv::Scalar grey(160, 160, 160), beam = alarm ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 200, 0);
  cv::circle(bgr, centre, r, grey, 1, cv::LINE_AA);
  for (int i = 0; i < ring.count() && i < static_cast<int>(reading.range_m.size()); ++i) {
    const double range = std::isfinite(reading.range_m[i]) ? std::min(reading.range_m[i], ring.max_range) : ring.max_range;
    const double yaw = ring.yaw_deg[i] * M_PI / 180;  // counter-clockwise from ahead: ahead is up, left is left
    const cv::Point tip(centre.x - static_cast<int>(std::lround(r * range / ring.max_range * std::sin(yaw))),
                        centre.y - static_cast<int>(std::lround(r * range / ring.max_range * std::cos(yaw))));
    cv::line(bgr, centre, tip, beam, 2, cv::LINE_AA);
  }
  char label[32];
  std::snprintf(label, sizeof label, "sonar (%.1f m)", ring.max_range);
  cv::putText(bgr, label, {centre.x - r, centre.y + r + static_cast<int>(14 * s)}, cv::FONT_HERSHEY_SIMPLEX, 0.4 * s,
              cv::Scalar(255, 255, 255), 1);
}

}  // namespace

// Each edge with a usable depth (disparity sigma at most max_sigma_px) at its pixel, NaN elsewhere.
void dense_maps(const FrameResult& r, const RectifiedGeometry& g, float max_sigma_px, cv::Mat& disparity, cv::Mat& sigma) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat1f d(g.height, g.width, nan), s(g.height, g.width, nan);
  const double bf = g.disparity_scale();
  for (const DetectedEdge& e : r.edges) {
    // An edge whose depth is still a guess is not a reconstruction: it stays out of the disparity.
    if (!(e.rho > 0) || e.sigma * bf > max_sigma_px) continue;
    d(e.y, e.x) = static_cast<float>(e.rho * bf);
    s(e.y, e.x) = static_cast<float>(e.sigma * bf);
  }
  disparity = d, sigma = s;
}

cv::Mat obstacle_mask(const FrameResult& r, const RectifiedGeometry& g) {
  cv::Mat1b obstacle(g.height, g.width, uchar(0));
  for (const DetectedEdge& e : r.edges)
    if (e.obstacle) obstacle(e.y, e.x) = 255;
  return obstacle;
}

ResultFrame result_row(const FrameResult& r) {
  ResultFrame row;
  row.t = r.t;
  row.vision_alarm = r.vision_alarm, row.sonar_alarm = r.sonar_alarm, row.alarm = r.alarm;
  row.n_edges = static_cast<int>(r.edges.size());
  row.n_obstacle_edges = r.obstacle_edges;
  row.nearest_obstacle_m = r.nearest_obstacle_m;
  row.ms = r.ms.total;
  row.vision_ok = r.blind == Blindness::none;
  return row;
}

OverlayLegend overlay_legend(const Sequence& seq, double max_disparity, Timestamp t) {
  OverlayLegend legend;
  legend.disparity_per_inverse_depth = seq.geometry().disparity_scale();
  legend.max_disparity = max_disparity;
  const auto after = std::upper_bound(seq.sonar().begin(), seq.sonar().end(), t,
                                      [](Timestamp v, const SonarReading& r) { return v < r.t; });
  if (seq.sonar_ring() && after != seq.sonar().begin()) legend.ring = &*seq.sonar_ring(), legend.sonar = &*(after - 1);
  return legend;
}

cv::Mat draw_overlay(const cv::Mat& left_grey, const cv::Mat& disparity, const cv::Mat& obstacle,
                     const ResultFrame& frame, const OverlayLegend& legend) {
  cv::Mat bgr;
  cv::cvtColor(left_grey, bgr, cv::COLOR_GRAY2BGR);
  bgr *= 0.6;  // dim the picture so the coloured pixels stand out
  cv::Mat scaled(disparity.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < disparity.rows; ++y)
    for (int x = 0; x < disparity.cols; ++x) {
      const float d = disparity.at<float>(y, x);
      if (std::isfinite(d)) scaled.at<uchar>(y, x) = cv::saturate_cast<uchar>(255.0 * d / legend.max_disparity);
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
  if (legend.disparity_per_inverse_depth > 0 && legend.max_disparity > 0) draw_colour_bar(bgr, legend, s);
  if (legend.ring && legend.sonar) draw_sonar_ring(bgr, *legend.ring, *legend.sonar, frame.sonar_alarm, s);
  return bgr;
}

}  // namespace thinobs
