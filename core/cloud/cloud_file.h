// One entry point for point-cloud files: the format is chosen by extension (.pcd, .ply, .bin
// for KITTI's x y z reflectance floats), or by the file's first bytes when the extension says
// nothing. Every reader is hostile-input safe; see pcd_io.h and ply_io.h.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/cloud/cloud_fields.h"

namespace furrow::cloud {

// The extensions read_cloud accepts, lower case with the dot: the one list the dataset layer,
// file pickers and drop handling use.
std::vector<std::string> cloud_extensions();
bool is_cloud_file(const std::filesystem::path& path);

// KITTI Velodyne scans: little-endian float32 records (x, y, z, reflectance 0..1), no header.
// Reflectance becomes `intensity` unchanged.
CloudReadResult decode_kitti_bin(std::string_view bytes, const std::string& name = "KITTI",
                                 const CloudReadOptions& options = {});
std::string encode_kitti_bin(const PointCloud& cloud);

// Reads any supported file; throws furrow::Error naming the file.
CloudReadResult read_cloud(const std::filesystem::path& path, const CloudReadOptions& options = {});
// Decodes bytes whose format is told by `name`'s extension or, failing that, by their content.
CloudReadResult decode_cloud(std::string_view bytes, const std::string& name, const CloudReadOptions& options = {});

// Writes by extension: .pcd (encoding "ascii", "binary" or "binary_compressed"), .ply ("ascii"
// or "binary"), .bin (encoding ignored). Atomic.
void write_cloud(const std::filesystem::path& path, const PointCloud& cloud, const std::string& encoding = "binary");

}  // namespace furrow::cloud
