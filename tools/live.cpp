#include "tools/live.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "host/io/calibration.hpp"
#include "host/io/rectify.hpp"
#include "host/pipeline/streaming_detector.hpp"
#include "tools/io/results.hpp"

namespace thinobs::cli {
namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t stop_requested = 0;
extern "C" void request_stop(int) { stop_requested = 1; }

bool is_device(const std::string& s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos; }

cv::VideoCapture open_capture(const std::string& what) {
  cv::VideoCapture c;
  if (is_device(what)) c.open(std::stoi(what), cv::CAP_ANY);
  else if (!c.open(what, cv::CAP_FFMPEG)) c.open(what, cv::CAP_ANY);  // FFmpeg for files; GStreamer, image lists otherwise
  if (!c.isOpened()) throw InputError::at(what, 0, is_device(what) ? "cannot open this camera device" : "cannot open this video");
  return c;
}

cv::Mat1b grey(const cv::Mat& frame) {
  if (frame.channels() == 1) return frame;
  cv::Mat1b g;
  cv::cvtColor(frame, g, frame.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

}  // namespace

int run_live(const LiveOptions& o, const Reporter& report) {
  if (o.config.mode != Mode::stereo)
    throw InputError("live: mono mode needs odometry for its scale, which live input has none of: use stereo");
  if (o.side_by_side == !o.right.empty())
    throw InputError("live: give --right for a second camera, or --side-by-side for one that holds both views");
  const StereoCalibration calibration = read_calibration(o.calibration);
  if (!calibration.right) throw InputError::at(o.calibration, 0, "has one camera: live stereo needs two");
  Rectifier rectifier = [&] {
    try {
      return Rectifier(calibration.left, calibration.right);
    } catch (const std::invalid_argument& e) {
      throw InputError::at(o.calibration, 0, e.what());
    }
  }();
  const RectifiedGeometry& g = rectifier.geometry();
  if (const auto problem = rig_problem(o.config, g)) throw InputError::at(o.calibration, 0, *problem);

  cv::VideoCapture left = open_capture(o.left), right;
  if (!o.side_by_side) right = open_capture(o.right);
  const bool from_file = !is_device(o.left);
  const double fps = o.fps > 0 ? o.fps : left.get(cv::CAP_PROP_FPS);
  if (from_file && !(fps > 0)) throw InputError::at(o.left, 0, "the video gives no frame rate: give it with --fps");
  const Timestamp step = from_file ? static_cast<Timestamp>(std::llround(1e9 / fps)) : 0;

  StreamingDetector detector(o.config, g, std::nullopt, Eigen::Isometry3d::Identity(), report);
  std::optional<ResultsWriter> writer;
  const OutputChoice choice = OutputChoice::parse("obstacle,edges", OutputChoice::Dense::none);
  if (!o.out.empty()) writer.emplace(o.out, choice, cv::Size(g.width, g.height));
  bool display = o.display;
  if (display && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    report.warning("no display here (neither DISPLAY nor WAYLAND_DISPLAY set): --display ignored");
    display = false;
  }
  stop_requested = 0;
  const auto previous_handler = std::signal(SIGINT, request_stop);

  std::cout << "#timestamp [ns],alarm,vision_alarm,sonar_alarm,n_obstacle_edges,latency_ms" << std::endl;
  const auto start = std::chrono::steady_clock::now();
  FrameResult r;
  cv::Mat frame_l, frame_r;
  int processed = 0;
  for (std::int64_t index = 0; !stop_requested && (o.max_frames == 0 || processed < o.max_frames); ++index) {
    // grab() both before decoding either: two devices' frames as close in time as they come.
    const bool grabbed = left.grab() && (o.side_by_side || right.grab());
    if (!grabbed || !left.retrieve(frame_l) || (!o.side_by_side && !right.retrieve(frame_r))) {
      if (!from_file) report.warning("frame " + std::to_string(index) + ": the camera gave no image; stopping");
      break;
    }
    const auto received = std::chrono::steady_clock::now();
    const Timestamp t = from_file ? index * step
                                  : std::chrono::duration_cast<std::chrono::nanoseconds>(received - start).count();
    cv::Mat1b l = grey(frame_l), rr;
    if (o.side_by_side) {
      if (l.cols % 2) throw InputError::at(o.left, 0, "frame " + std::to_string(index) + ": an odd width cannot be split in two views");
      rr = l.colRange(l.cols / 2, l.cols).clone();
      l = l.colRange(0, l.cols / 2).clone();
    } else {
      rr = grey(frame_r);
    }
    if (l.cols != calibration.left.width || l.rows != calibration.left.height || rr.size() != l.size())
      throw InputError::at(o.left, 0, "frame " + std::to_string(index) + ": " + std::to_string(l.cols) + "x" +
                                          std::to_string(l.rows) + " views where the calibration is for " +
                                          std::to_string(calibration.left.width) + "x" + std::to_string(calibration.left.height));
    const cv::Mat1b rect_l = rectifier.left(l), rect_r = rectifier.right(rr);
    detector.process(t, rect_l, rect_r, r);
    const double latency_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - received).count();
    std::cout << t << "," << r.alarm << "," << r.vision_alarm << "," << r.sonar_alarm << "," << r.obstacle_edges << ","
              << std::fixed << std::setprecision(1) << latency_ms << std::defaultfloat << std::endl;
    const ResultFrame row = result_row(r);
    if (writer || display) {
      FrameProducts products;
      products.obstacle = obstacle_mask(r, g);
      if (display) {
        dense_maps(r, g, static_cast<float>(o.config.output_sigma_px), products.disparity, products.sigma);
        OverlayLegend legend;
        legend.disparity_per_inverse_depth = g.disparity_scale();
        legend.max_disparity = g.disparity_scale() / o.config.volume.z_min;
        cv::imshow("thinobs", draw_overlay(rect_l, products.disparity, products.obstacle, row, legend));
        const int key = cv::waitKey(1);
        if (key == 'q' || key == 27) stop_requested = 1;
      }
      if (writer) {
        products.disparity.release(), products.sigma.release();  // no ground truth live: no dense maps
        products.edges = &r.edges;
        products.disparity_per_inverse_depth = g.disparity_scale();
        writer->write(row, products);
      }
    }
    ++processed;
  }
  std::signal(SIGINT, previous_handler);
  return processed;
}

}  // namespace thinobs::cli
