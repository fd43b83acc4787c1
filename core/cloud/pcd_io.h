// PCD files (Point Cloud Library format v0.7, also as MATLAB writes it): all three DATA kinds
// (ascii, binary, binary_compressed with LZF), any field set and order, mixed types. The reader
// treats the file as hostile: every count in the header is checked against the bytes present
// before anything is allocated, and each problem is one furrow::Error naming the file.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "core/cloud/cloud_fields.h"
#include "core/cloud/point_cloud.h"

namespace furrow::cloud {

enum class PcdData { Ascii, Binary, BinaryCompressed };

// The bytes of a PCD holding `cloud`: fields x y z, then intensity, ring (U2) and azimuth where
// the cloud has them. Unorganised: WIDTH = points, HEIGHT = 1.
std::string encode_pcd(const PointCloud& cloud, PcdData data = PcdData::Binary);
// Writes encode_pcd(cloud, data) to `path` atomically.
void write_pcd(const std::filesystem::path& path, const PointCloud& cloud, PcdData data = PcdData::Binary);

// Parses PCD bytes; `name` (the file) starts every error message.
CloudReadResult decode_pcd_file(std::string_view bytes, const std::string& name = "PCD",
                                const CloudReadOptions& options = {});
// Shorthands returning only the points.
PointCloud decode_pcd(std::string_view bytes, const std::string& name = "PCD");
PointCloud read_pcd(const std::filesystem::path& path);

}  // namespace furrow::cloud
