#include "tools/io/point_cloud.hpp"

#include <cstring>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <string>

#include "host/report.hpp"

namespace thinobs {
namespace fs = std::filesystem;

CloudPoint edge_point(const DetectedEdge& e, const RectifiedGeometry& g) {
  const double z = 1 / e.rho;
  const Eigen::Vector3d p = g.back_project(e.sx, e.sy, z);
  CloudPoint c;
  c.x = static_cast<float>(p.x()), c.y = static_cast<float>(p.y()), c.z = static_cast<float>(p.z());
  c.sigma = static_cast<float>(e.sigma * z * z);  // d(1/rho) = sigma / rho^2
  c.obstacle = e.obstacle;
  return c;
}

std::vector<CloudPoint> camera_cloud(const FrameResult& r, const RectifiedGeometry& g, float max_sigma_px, double far_m) {
  const double bf = g.disparity_scale();
  std::vector<CloudPoint> points;
  std::vector<uchar> nearness;
  for (const DetectedEdge& e : r.edges) {
    if (!(e.rho > 0) || e.sigma * bf > max_sigma_px) continue;
    points.push_back(edge_point(e, g));
    nearness.push_back(cv::saturate_cast<uchar>(255.0 * (1 - std::min(1 / e.rho, far_m) / far_m)));
  }
  if (points.empty()) return points;
  cv::Mat colours;
  cv::applyColorMap(cv::Mat(nearness).reshape(1, 1), colours, cv::COLORMAP_JET);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const cv::Vec3b bgr = points[i].obstacle ? cv::Vec3b(255, 0, 255) : colours.at<cv::Vec3b>(0, static_cast<int>(i));
    points[i].blue = bgr[0], points[i].green = bgr[1], points[i].red = bgr[2];
  }
  return points;
}

void write_ply(const fs::path& file, const std::vector<CloudPoint>& points) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment thinobs edges with depth [m]\nelement vertex " << points.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nproperty float sigma\n"
           "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar obstacle\nend_header\n";
    for (const CloudPoint& p : points) {
      char record[20];  // packed, as PLY stores it: 4 floats, 4 bytes (x86-64 and ARM: little-endian)
      const float xyzs[4] = {p.x, p.y, p.z, p.sigma};
      std::memcpy(record, xyzs, sizeof xyzs);
      record[16] = static_cast<char>(p.red), record[17] = static_cast<char>(p.green), record[18] = static_cast<char>(p.blue);
      record[19] = p.obstacle ? 1 : 0;
      out.write(record, sizeof record);
    }
    out.close();
    if (!out) throw InputError::at(tmp, 0, "cannot write (is the folder writable, the disk full?)");
  }
  std::error_code e;
  fs::rename(tmp, file, e);
  if (e) throw InputError::at(file, 0, "cannot write: " + e.message());
}

}  // namespace thinobs
