// `thinobs eval --plot`: the PR curve and the completeness curve as a PNG,
// drawn with OpenCV so that no plotting stack is needed on a robot.
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host/report.hpp"
#include "tools/eval/evaluate.hpp"

namespace thinobs::eval {

namespace {

const cv::Scalar kColours[] = {{200, 80, 20}, {30, 30, 220}, {40, 160, 40}, {160, 40, 160}, {20, 160, 200}, {90, 90, 90}};

struct Axes {
  cv::Rect box;
  double x0, x1, y0, y1;
  bool log_x;
  cv::Point at(double x, double y) const {
    const double fx = log_x ? (std::log(x) - std::log(x0)) / (std::log(x1) - std::log(x0)) : (x - x0) / (x1 - x0);
    const double fy = (y - y0) / (y1 - y0);
    return {box.x + static_cast<int>(std::lround(fx * box.width)), box.y + box.height - static_cast<int>(std::lround(fy * box.height))};
  }
};

void draw_axes(cv::Mat& img, const Axes& ax, const std::string& title, const std::string& xlabel, const std::string& ylabel,
               const std::vector<double>& xticks) {
  const cv::Scalar grid(225, 225, 225), black(0, 0, 0);
  for (double y = 0; y <= 1.0001; y += 0.2) {
    cv::line(img, ax.at(ax.x0, y), ax.at(ax.x1, y), grid, 1);
    char b[16];
    std::snprintf(b, sizeof b, "%.1f", y);
    cv::putText(img, b, ax.at(ax.x0, y) + cv::Point(-34, 5), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  }
  for (double x : xticks) {
    cv::line(img, ax.at(x, ax.y0), ax.at(x, ax.y1), grid, 1);
    char b[16];
    std::snprintf(b, sizeof b, "%g", x);
    cv::putText(img, b, ax.at(x, ax.y0) + cv::Point(-8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, ax.box, black, 1);
  cv::putText(img, title, {ax.box.x, ax.box.y - 30}, cv::FONT_HERSHEY_SIMPLEX, 0.55, black, 1, cv::LINE_AA);
  cv::putText(img, xlabel, {ax.box.x + ax.box.width / 2 - 40, ax.box.y + ax.box.height + 40}, cv::FONT_HERSHEY_SIMPLEX,
              0.45, black, 1, cv::LINE_AA);
  cv::putText(img, ylabel, {ax.box.x - 60, ax.box.y - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black, 1, cv::LINE_AA);
}

}  // namespace

void plot(const std::filesystem::path& png, const std::vector<std::pair<std::string, nlohmann::json>>& curves,
          const std::string& title) {
  cv::Mat img(480, 1000, CV_8UC3, cv::Scalar(255, 255, 255));
  const Axes pr{{70, 80, 380, 320}, 0, 1, 0, 1, false};
  const Axes comp{{560, 80, 380, 320}, 0.5, 10, 0, 1, true};
  draw_axes(img, pr, "precision / recall (tau0 = 2 px, tau1 swept)", "recall", "precision", {0, 0.2, 0.4, 0.6, 0.8, 1.0});
  draw_axes(img, comp, "completeness", "disparity error tau [px]", "share of GT edges", {0.5, 1, 2, 3, 5, 10});
  cv::putText(img, title, {70, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  int k = 0;
  for (const auto& [name, j] : curves) {
    const cv::Scalar colour = kColours[k % 6];
    std::vector<cv::Point> pts;
    for (const auto& p : j["pr"])
      if (!p["precision"].is_null() && !p["recall"].is_null())
        pts.push_back(pr.at(p["recall"].get<double>(), p["precision"].get<double>()));
    if (!pts.empty()) {
      pts.insert(pts.begin(), cv::Point(pr.at(0, 0).x, pts.front().y));  // precision held flat down to recall 0
      cv::polylines(img, pts, false, colour, 2, cv::LINE_AA);
      for (const auto& p : pts) cv::circle(img, p, 3, colour, cv::FILLED, cv::LINE_AA);
    }
    std::vector<cv::Point> cpts;
    for (const char* key : {"0.5", "1", "2", "3", "5", "10"})
      if (!j["completeness"][key].is_null())
        cpts.push_back(comp.at(std::stod(key), j["completeness"][key].get<double>()));
    if (!cpts.empty()) {
      cv::polylines(img, cpts, false, colour, 2, cv::LINE_AA);
      for (const auto& p : cpts) cv::circle(img, p, 3, colour, cv::FILLED, cv::LINE_AA);
    }
    std::string label = name;
    if (!j["aucpr"].is_null()) {
      char b[32];
      std::snprintf(b, sizeof b, "  AUCPR %.3f", j["aucpr"].get<double>());
      label += b;
    }
    cv::rectangle(img, cv::Rect(70 + 300 * k, 448, 14, 14), colour, cv::FILLED);
    cv::putText(img, label, {90 + 300 * k, 460}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    ++k;
  }
  if (!cv::imwrite(png.string(), img)) throw InputError::at(png, 0, "cannot write plot");
}

}  // namespace thinobs::eval
