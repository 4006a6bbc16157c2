#include "tools/baseline/sgbm.hpp"

#include <chrono>
#include <cmath>

#include "host/pipeline/sonar_alarm.hpp"
#include "tools/io/results.hpp"

namespace thinobs::baseline {

cv::Ptr<cv::StereoSGBM> make_sgbm(int width, bool three_way) {
  const int block = 5;
  const int disparities = std::max(16, static_cast<int>(std::lround(64.0 * width / 640.0 / 16.0)) * 16);
  return cv::StereoSGBM::create(0, disparities, block, 8 * block * block, 32 * block * block, /*disp12MaxDiff=*/1,
                                /*preFilterCap=*/63, /*uniquenessRatio=*/10, /*speckleWindowSize=*/100,
                                /*speckleRange=*/2, three_way ? cv::StereoSGBM::MODE_SGBM_3WAY : cv::StereoSGBM::MODE_SGBM);
}

cv::Mat1f sgbm_disparity(cv::StereoSGBM& sgbm, const cv::Mat& left, const cv::Mat& right) {
  cv::Mat raw;
  sgbm.compute(left, right, raw);  // CV_16S, 4 fractional bits
  cv::Mat1f out(raw.size());
  const int invalid = (sgbm.getMinDisparity() - 1) * 16;
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x) {
      const short d = raw.at<short>(y, x);
      out(y, x) = d <= invalid ? std::numeric_limits<float>::quiet_NaN() : d / 16.0f;
    }
  return out;
}

cv::Mat1b label_volume(const cv::Mat1f& disparity, const RectifiedGeometry& g, const Volume& volume, double* nearest_m) {
  cv::Mat1b mask(disparity.size(), uchar(0));
  double nearest = std::numeric_limits<double>::infinity();
  for (int y = 0; y < disparity.rows; ++y)
    for (int x = 0; x < disparity.cols; ++x) {
      const float d = disparity(y, x);
      if (!(d > 0)) continue;
      const Eigen::Vector3d p = g.back_project(x, y, g.disparity_to_depth(d));
      if (!volume.contains(p)) continue;
      mask(y, x) = 255;
      nearest = std::min(nearest, p.norm());
    }
  if (nearest_m) *nearest_m = std::isfinite(nearest) ? nearest : kNaN;
  return mask;
}

int run_sgbm(const Sequence& seq, const std::filesystem::path& out, const SgbmOptions& opt,
             const std::function<void(int, int)>& progress) {
  if (!seq.stereo()) throw InputError::at(seq.dir() / "mav0" / "cam1", 0, "SGBM needs a stereo pair: no cam1");
  const RectifiedGeometry& g = seq.geometry();
  std::string volume_source = "--volume";
  Volume volume;
  if (opt.volume) volume = *opt.volume;
  else if (seq.volume()) volume = *seq.volume(), volume_source = "gt/volume.yaml";
  else volume = ground_robot_volume(), volume_source = "default (the ground robot's, as the generator writes it)";

  std::optional<SonarAlarm> sonar;
  if (seq.sonar_ring()) sonar.emplace(*seq.sonar_ring(), volume, g.T_B_C.inverse());

  const auto sgbm = make_sgbm(g.width, opt.three_way);
  OutputChoice choice = OutputChoice::all_dense();
  choice.overlay = opt.overlay;
  ResultsWriter writer(out, choice, {g.width, g.height});
  const cv::Mat1f no_sigma(g.height, g.width, std::numeric_limits<float>::quiet_NaN());
  const int min_pixels = std::max(1, static_cast<int>(std::lround(opt.min_obstacle_share * g.width * g.height)));
  int written = 0, skipped = 0;
  double total_ms = 0;
  for (std::size_t i = 0; i < seq.frame_count(); ++i) {
    const auto frame = seq.load(i);
    if (!frame) {
      ++skipped;
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    const cv::Mat1f disparity = sgbm_disparity(*sgbm, frame->left, frame->right);
    ResultFrame r;
    r.t = frame->t;
    const cv::Mat1b obstacle = label_volume(disparity, g, volume, &r.nearest_obstacle_m);
    r.n_edges = cv::countNonZero(disparity == disparity);  // every pixel with a disparity
    r.n_obstacle_edges = cv::countNonZero(obstacle);
    r.vision_alarm = r.n_obstacle_edges >= min_pixels;
    if (sonar) {
      sonar->advance_to(frame->t, seq.sonar());
      r.sonar_alarm = sonar->alarm();
    }
    r.alarm = r.vision_alarm || r.sonar_alarm;
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_ms += r.ms;
    writer.write(r, disparity, no_sigma, obstacle,
                 opt.overlay ? draw_overlay(frame->left, disparity, obstacle, r, overlay_legend(seq, sgbm->getNumDisparities(), r.t))
                             : cv::Mat());
    ++written;
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(seq.frame_count()));
  }
  nlohmann::json summary = {
      {"method", "sgbm"},
      {"sequence", seq.dir().string()},
      {"frames_written", written},
      {"frames_skipped", skipped},
      {"ms_per_frame", written ? total_ms / written : 0.0},
      {"fps", total_ms > 0 ? 1000.0 * written / total_ms : 0.0},
      {"configuration",
       {{"mode", opt.three_way ? "MODE_SGBM_3WAY" : "MODE_SGBM"},
        {"block_size", 5},
        {"num_disparities", sgbm->getNumDisparities()},
        {"P1", sgbm->getP1()},
        {"P2", sgbm->getP2()},
        {"uniqueness_ratio", sgbm->getUniquenessRatio()},
        {"speckle_window", sgbm->getSpeckleWindowSize()},
        {"speckle_range", sgbm->getSpeckleRange()},
        {"min_obstacle_pixels", min_pixels}}},
      {"volume", volume_json(volume, volume_source)},
      {"sonar", sonar.has_value()},
      {"backend", "opencv"},
      {"device", "cpu"}};
  writer.write_summary(summary);
  return written;
}

}  // namespace thinobs::baseline
