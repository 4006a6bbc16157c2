#pragma once
// Portable Float Map, as Middlebury uses it: "Pf" (grey) or "PF" (colour),
// width height, a scale whose sign gives the byte order (negative = little-endian),
// rows stored bottom to top.
#include <filesystem>
#include <opencv2/core.hpp>

#include "host/report.hpp"

namespace thinobs::pfm {

// CV_32FC1 for "Pf", CV_32FC3 for "PF", top row first. Throws InputError naming the file.
cv::Mat read(const std::filesystem::path& file);

enum class ByteOrder { little, big };
// Writes CV_32FC1 or CV_32FC3; little-endian (scale -1) unless asked otherwise.
void write(const std::filesystem::path& file, const cv::Mat& image, ByteOrder order = ByteOrder::little);

}  // namespace thinobs::pfm
