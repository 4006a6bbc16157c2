#include "tools/io/edge_list.hpp"

#include <zip.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>

#include "host/report.hpp"

namespace thinobs {
namespace fs = std::filesystem;

namespace {

// NPY format 1.0: magic, version, header length, a Python dict literal padded
// so that the data starts on a 64-byte boundary.
std::string npy_header(const std::string& descr, const std::string& shape) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  const std::size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::string h = "\x93NUMPY";
  h += char(1), h += char(0);
  h += char(dict.size() & 0xff), h += char(dict.size() >> 8);
  return h + dict;
}

template <class T>
std::string npy_column(const std::string& descr, const std::vector<T>& values) {
  std::string out = npy_header(descr, "(" + std::to_string(values.size()) + ",)");
  out.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));  // x86-64 and ARM: little-endian
  return out;
}

template <class T>
std::string npy_scalar(const std::string& descr, T value) {
  std::string out = npy_header(descr, "()");
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
  return out;
}

std::uint16_t half_bits(double v) { return Eigen::numext::bit_cast<std::uint16_t>(Eigen::half(static_cast<float>(v))); }

// float16 rounded to `keep` mantissa bits (of 10), to nearest.
std::uint16_t half_bits_rounded(double v, int keep) {
  const int drop = 10 - keep;
  const std::uint32_t h = half_bits(v);
  if ((h & 0x7c00) == 0x7c00) return static_cast<std::uint16_t>(h);  // inf, NaN
  return static_cast<std::uint16_t>(((h + (1u << (drop - 1))) >> drop) << drop);
}

float half_value(std::uint16_t bits) { return static_cast<float>(Eigen::numext::bit_cast<Eigen::half>(bits)); }

constexpr int kSigmaMantissaBits = 5;

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};

// One column: its dtype as NPY spells it, its shape, its bytes.
struct Column {
  std::string descr;
  std::vector<std::size_t> shape;
  std::string data;
};

Column parse_npy(const fs::path& file, const std::string& name, const std::string& bytes) {
  const auto bad = [&](const std::string& why) { return InputError::at(file, 0, name + ": " + why); };
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw bad("not an NPY array");
  if (bytes[6] != 1) throw bad("NPY version " + std::to_string(int(bytes[6])) + " (expected 1)");
  const std::size_t length = static_cast<unsigned char>(bytes[8]) | static_cast<unsigned char>(bytes[9]) << 8;
  if (bytes.size() < 10 + length) throw bad("header longer than the array");
  const std::string dict = bytes.substr(10, length);
  const auto value = [&](const std::string& key) {
    const std::size_t at = dict.find("'" + key + "': ");
    if (at == std::string::npos) throw bad("header has no '" + key + "'");
    return dict.substr(at + key.size() + 4);
  };
  Column c;
  const std::string descr = value("descr");
  if (descr.empty() || descr[0] != '\'') throw bad("descr is not a string");
  c.descr = descr.substr(1, descr.find('\'', 1) - 1);
  if (value("fortran_order").rfind("False", 0) != 0) throw bad("Fortran order");
  const std::string shape = value("shape");
  if (shape.empty() || shape[0] != '(') throw bad("shape is not a tuple");
  const std::string inside = shape.substr(1, shape.find(')') - 1);
  std::size_t pos = 0;
  while (pos < inside.size()) {
    std::size_t used = 0;
    c.shape.push_back(std::stoul(inside.substr(pos), &used));
    pos += used;
    while (pos < inside.size() && (inside[pos] == ',' || inside[pos] == ' ')) ++pos;
  }
  c.data = bytes.substr(10 + length);
  return c;
}

template <class T>
std::vector<T> column_values(const fs::path& file, const std::string& name, const Column& c, const std::string& descr) {
  if (c.descr != descr) throw InputError::at(file, 0, name + ": dtype " + c.descr + " (expected " + descr + ")");
  const std::size_t n = c.shape.empty() ? 1 : c.shape[0];
  if (c.shape.size() > 1 || c.data.size() != n * sizeof(T))
    throw InputError::at(file, 0, name + ": " + std::to_string(c.data.size()) + " bytes for " + std::to_string(n) + " values");
  std::vector<T> v(n);
  std::memcpy(v.data(), c.data.data(), c.data.size());
  return v;
}

}  // namespace

void write_edge_list(const fs::path& file, Timestamp t, const std::vector<DetectedEdge>& edges,
                     double disparity_per_inverse_depth) {
  std::vector<std::uint16_t> x, y, inverse_depth, sigma;
  std::vector<std::uint8_t> frames, obstacle;
  for (const DetectedEdge& e : edges) {
    x.push_back(static_cast<std::uint16_t>(e.x));
    y.push_back(static_cast<std::uint16_t>(e.y));
    inverse_depth.push_back(half_bits(e.rho));
    sigma.push_back(half_bits_rounded(e.sigma, kSigmaMantissaBits));
    frames.push_back(static_cast<std::uint8_t>(std::clamp(e.frames, 0, 255)));
    obstacle.push_back(e.obstacle ? 1 : 0);
  }
  // zip_source_buffer keeps pointers: the columns live until zip_close.
  const std::vector<std::pair<std::string, std::string>> columns{
      {"timestamp.npy", npy_scalar<std::int64_t>("<i8", t)},
      {"disparity_per_inverse_depth.npy", npy_scalar<double>("<f8", disparity_per_inverse_depth)},
      {"x.npy", npy_column("<u2", x)},
      {"y.npy", npy_column("<u2", y)},
      {"inverse_depth.npy", npy_column("<f2", inverse_depth)},
      {"sigma.npy", npy_column("<f2", sigma)},
      {"frames.npy", npy_column("|u1", frames)},
      {"obstacle.npy", npy_column("|b1", obstacle)},
  };
  const fs::path tmp = file.string() + ".tmp";
  int error = 0;
  std::unique_ptr<zip_t, ZipCloser> z(zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error));
  if (!z) throw InputError::at(tmp, 0, "cannot create (is the folder writable?)");
  for (const auto& [name, bytes] : columns) {
    zip_source_t* source = zip_source_buffer(z.get(), bytes.data(), bytes.size(), 0);
    const zip_int64_t index = source ? zip_file_add(z.get(), name.c_str(), source, ZIP_FL_ENC_UTF_8) : -1;
    if (index < 0) {
      if (source) zip_source_free(source);
      throw InputError::at(tmp, 0, "cannot add " + name + ": " + zip_strerror(z.get()));
    }
    zip_set_file_compression(z.get(), static_cast<zip_uint64_t>(index), ZIP_CM_DEFLATE, 6);
  }
  if (zip_close(z.get()) != 0) throw InputError::at(tmp, 0, std::string("cannot write (is the disk full?): ") + zip_strerror(z.get()));
  z.release();
  std::error_code e;
  fs::rename(tmp, file, e);
  if (e) throw InputError::at(file, 0, "cannot write: " + e.message());
}

EdgeList read_edge_list(const fs::path& file) {
  int error = 0;
  std::unique_ptr<zip_t, ZipCloser> z(zip_open(file.c_str(), ZIP_RDONLY, &error));
  if (!z) throw InputError::at(file, 0, "not a readable .npz (zip) archive");
  const auto member = [&](const std::string& name) {
    zip_stat_t st;
    if (zip_stat(z.get(), (name + ".npy").c_str(), 0, &st) != 0) throw InputError::at(file, 0, "no column " + name);
    std::string bytes(st.size, '\0');
    zip_file_t* f = zip_fopen(z.get(), (name + ".npy").c_str(), 0);
    const zip_int64_t got = f ? zip_fread(f, bytes.data(), st.size) : -1;
    if (f) zip_fclose(f);
    if (got != static_cast<zip_int64_t>(st.size)) throw InputError::at(file, 0, name + ": cannot be read whole");
    return parse_npy(file, name, bytes);
  };
  EdgeList list;
  list.t = column_values<std::int64_t>(file, "timestamp", member("timestamp"), "<i8").at(0);
  list.disparity_per_inverse_depth =
      column_values<double>(file, "disparity_per_inverse_depth", member("disparity_per_inverse_depth"), "<f8").at(0);
  const auto x = column_values<std::uint16_t>(file, "x", member("x"), "<u2");
  const auto y = column_values<std::uint16_t>(file, "y", member("y"), "<u2");
  const auto rho = column_values<std::uint16_t>(file, "inverse_depth", member("inverse_depth"), "<f2");
  const auto sigma = column_values<std::uint16_t>(file, "sigma", member("sigma"), "<f2");
  const auto frames = column_values<std::uint8_t>(file, "frames", member("frames"), "|u1");
  const auto obstacle = column_values<std::uint8_t>(file, "obstacle", member("obstacle"), "|b1");
  const std::size_t n = x.size();
  if (y.size() != n || rho.size() != n || sigma.size() != n || frames.size() != n || obstacle.size() != n)
    throw InputError::at(file, 0, "columns of different lengths");
  list.edges.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    list.edges[i] = {x[i], y[i], half_value(rho[i]), half_value(sigma[i]), frames[i], obstacle[i] != 0};
  return list;
}

}  // namespace thinobs
