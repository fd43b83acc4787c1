// Format dispatch for point-cloud files and the KITTI .bin codec; see cloud_file.h.
#include "core/cloud/cloud_file.h"

#include <algorithm>
#include <cstring>

#include "core/cloud/pcd_io.h"
#include "core/cloud/ply_io.h"
#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace furrow::cloud {
namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string e = path.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

}  // namespace

std::vector<std::string> cloud_extensions() { return {".pcd", ".ply", ".bin"}; }

bool is_cloud_file(const std::filesystem::path& path) {
  const std::string e = lower_extension(path);
  const std::vector<std::string> all = cloud_extensions();
  return std::find(all.begin(), all.end(), e) != all.end();
}

CloudReadResult decode_kitti_bin(std::string_view bytes, const std::string& name, const CloudReadOptions& options) {
  if (bytes.size() % 16 != 0)
    throw Error(name + ": " + std::to_string(bytes.size()) +
                " bytes is not a whole number of 16-byte KITTI points (x y z reflectance floats): truncated, or not a "
                "KITTI scan");
  const uint64_t n = bytes.size() / 16;
  FieldMap map;
  map.x = 0, map.y = 1, map.z = 2, map.intensity = 3;
  PointAssembler out(map, options, name);
  out.reserve(n, n);
  double v[4];
  for (uint64_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k)
      v[k] = read_scalar(reinterpret_cast<const unsigned char*>(bytes.data()) + 16 * i + 4 * k, 'F', 4);
    out.add(v, i);
  }
  CloudReadResult r;
  r.info.format = "kitti";
  r.info.encoding = "binary";
  r.info.fields = {"x", "y", "z", "intensity"};
  r.info.width = n;
  r.info.points_in_file = n;
  r.info.skipped_non_finite = out.skipped();
  r.cloud = out.take();
  return r;
}

std::string encode_kitti_bin(const PointCloud& cloud) {
  std::string out(16 * cloud.size(), '\0');
  for (size_t i = 0; i < cloud.size(); ++i) {
    const LidarPoint& p = cloud.points[i];
    const float v[4] = {p.x, p.y, p.z, p.intensity};
    std::memcpy(out.data() + 16 * i, v, 16);
  }
  return out;
}

CloudReadResult decode_cloud(std::string_view bytes, const std::string& name, const CloudReadOptions& options) {
  const std::string e = lower_extension(name);
  if (e == ".pcd") return decode_pcd_file(bytes, name, options);
  if (e == ".ply") return decode_ply(bytes, name, options);
  if (e == ".bin") return decode_kitti_bin(bytes, name, options);
  if (bytes.substr(0, 4) == "ply\n" || bytes.substr(0, 5) == "ply\r\n") return decode_ply(bytes, name, options);
  if (bytes.substr(0, 6) == "# .PCD" || bytes.substr(0, 7) == "VERSION") return decode_pcd_file(bytes, name, options);
  throw Error(name + ": not a point cloud Furrow reads (expected .pcd, .ply or KITTI .bin)");
}

CloudReadResult read_cloud(const std::filesystem::path& path, const CloudReadOptions& options) {
  return decode_cloud(io::read_file(path), path.string(), options);
}

void write_cloud(const std::filesystem::path& path, const PointCloud& cloud, const std::string& encoding) {
  const std::string e = lower_extension(path);
  if (e == ".pcd") {
    PcdData d = PcdData::Binary;
    if (encoding == "ascii") d = PcdData::Ascii;
    else if (encoding == "binary_compressed" || encoding == "compressed") d = PcdData::BinaryCompressed;
    else require(encoding == "binary", "unknown PCD encoding '" + encoding + "': use ascii, binary or binary_compressed");
    write_pcd(path, cloud, d);
  } else if (e == ".ply") {
    require(encoding == "ascii" || encoding == "binary", "unknown PLY encoding '" + encoding + "': use ascii or binary");
    write_ply(path, cloud, encoding == "ascii" ? PlyFormat::Ascii : PlyFormat::BinaryLittleEndian);
  } else if (e == ".bin") {
    io::write_file_atomic(path, encode_kitti_bin(cloud));
  } else {
    throw Error(path.string() + ": cannot tell the cloud format from the extension (use .pcd, .ply or .bin)");
  }
}

}  // namespace furrow::cloud
