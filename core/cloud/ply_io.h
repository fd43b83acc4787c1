// PLY point clouds (Stanford format, as CloudCompare, Open3D and MATLAB write them): ascii,
// binary_little_endian and binary_big_endian; the vertex element's scalar properties feed
// x y z and, where present, intensity, ring and azimuth. Faces and other elements after the
// vertices are ignored; fixed-size elements before them are skipped.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "core/cloud/cloud_fields.h"

namespace furrow::cloud {

enum class PlyFormat { Ascii, BinaryLittleEndian };

std::string encode_ply(const PointCloud& cloud, PlyFormat format = PlyFormat::BinaryLittleEndian);
void write_ply(const std::filesystem::path& path, const PointCloud& cloud,
               PlyFormat format = PlyFormat::BinaryLittleEndian);

// Parses PLY bytes; `name` starts every error message. Counts are checked against the bytes
// present before anything is allocated.
CloudReadResult decode_ply(std::string_view bytes, const std::string& name = "PLY", const CloudReadOptions& options = {});

}  // namespace furrow::cloud
