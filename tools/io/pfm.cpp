#include "tools/io/pfm.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "host/report.hpp"

namespace thinobs::pfm {
namespace fs = std::filesystem;

namespace {

constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

std::string next_token(std::istream& in) {
  std::string t;
  in >> t;
  return t;
}

void swap_bytes(float* data, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    std::uint32_t u;
    std::memcpy(&u, &data[i], 4);
    u = __builtin_bswap32(u);
    std::memcpy(&data[i], &u, 4);
  }
}

}  // namespace

cv::Mat read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError::at(file, 0, "cannot open PFM");
  const std::string magic = next_token(in);
  int channels = 0;
  if (magic == "Pf") channels = 1;
  else if (magic == "PF") channels = 3;
  else throw InputError::at(file, 0, "not a PFM file (magic '" + magic + "')");
  int width = 0, height = 0;
  double scale = 0;
  try {
    width = std::stoi(next_token(in));
    height = std::stoi(next_token(in));
    scale = std::stod(next_token(in));
  } catch (const std::exception&) {
    throw InputError::at(file, 0, "malformed PFM header");
  }
  if (width <= 0 || height <= 0 || width > 1 << 16 || height > 1 << 16)
    throw InputError::at(file, 0, "bad PFM size " + std::to_string(width) + "x" + std::to_string(height));
  if (scale == 0) throw InputError::at(file, 0, "PFM scale must not be 0");
  in.get();  // exactly one whitespace character ends the header
  // The header's size against the file's, before anything is allocated: a
  // damaged header must not ask for gigabytes.
  const std::size_t row_bytes = static_cast<std::size_t>(width) * channels * sizeof(float);
  const auto data_start = static_cast<std::uintmax_t>(in.tellg());
  std::error_code size_error;
  const std::uintmax_t file_bytes = fs::file_size(file, size_error);
  if (size_error || file_bytes < data_start || (file_bytes - data_start) / row_bytes < static_cast<std::uintmax_t>(height))
    throw InputError::at(file, 0, "PFM data is truncated: the header says " + std::to_string(width) + "x" +
                                      std::to_string(height) + ", more than the file holds");
  cv::Mat image(height, width, channels == 1 ? CV_32FC1 : CV_32FC3);
  for (int y = height - 1; y >= 0; --y) {
    in.read(reinterpret_cast<char*>(image.ptr<float>(y)), static_cast<std::streamsize>(row_bytes));
    if (!in) throw InputError::at(file, 0, "PFM data is truncated");
  }
  const bool file_little = scale < 0;
  if (file_little != kHostLittleEndian) swap_bytes(image.ptr<float>(), image.total() * channels);
  return image;
}

void write(const fs::path& file, const cv::Mat& image, ByteOrder order) {
  if (image.depth() != CV_32F || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("pfm::write needs a CV_32FC1 or CV_32FC3 image");
  std::ofstream out(file, std::ios::binary);
  if (!out) throw InputError::at(file, 0, "cannot create PFM");
  const bool little = order == ByteOrder::little;
  out << (image.channels() == 1 ? "Pf" : "PF") << "\n"
      << image.cols << " " << image.rows << "\n"
      << (little ? "-1" : "1") << "\n";
  cv::Mat row(1, image.cols, image.type());
  for (int y = image.rows - 1; y >= 0; --y) {
    image.row(y).copyTo(row);
    if (little != kHostLittleEndian) swap_bytes(row.ptr<float>(), row.total() * row.channels());
    out.write(reinterpret_cast<const char*>(row.ptr<float>()),
              static_cast<std::streamsize>(row.total() * row.elemSize()));
  }
  out.close();  // a full disk shows when the last buffer goes out
  if (!out) throw InputError::at(file, 0, "write failed (is the disk full?)");
}

}  // namespace thinobs::pfm
