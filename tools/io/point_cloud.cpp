#include "tools/io/point_cloud.hpp"

#include <cstring>
#include <fstream>
#include <string>

#include "host/report.hpp"

namespace thinobs {
namespace fs = std::filesystem;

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
