// PCD files (Point Cloud Library format, version 0.7): the writer produces binary PCDs with
// fields x y z intensity ring azimuth; the reader takes ASCII and binary PCDs with any field
// layout that has x y z, and rejects NaN coordinates and malformed headers with a message
// saying what to fix.
#pragma once
#include <filesystem>
#include <string>

#include "core/cloud/point_cloud.h"

namespace furrow::cloud {

// Writes `cloud` as a binary PCD (unorganised: WIDTH = points, HEIGHT = 1), atomically.
void write_pcd(const std::filesystem::path& path, const PointCloud& cloud);
// The bytes write_pcd would write.
std::string encode_pcd(const PointCloud& cloud);

// Reads an ASCII or binary PCD. Optional fields (intensity, ring, azimuth) are taken when
// present; other fields are skipped. Throws furrow::Error naming the file and the problem.
PointCloud read_pcd(const std::filesystem::path& path);
// Parses PCD bytes; `name` is used in error messages.
PointCloud decode_pcd(const std::string& bytes, const std::string& name = "PCD");

}  // namespace furrow::cloud
