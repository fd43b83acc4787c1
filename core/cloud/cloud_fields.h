// What point-cloud files have in common, whatever the container (PCD, PLY): a record of typed
// fields, the mapping from field names to LidarPoint attributes, and the checks every reader
// applies to a point before it enters a PointCloud (finite coordinates, a ring that fits).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/cloud/point_cloud.h"

namespace furrow::cloud {

// One scalar field of a binary record. type: 'F' float, 'U' unsigned, 'I' signed; size in bytes.
struct Field {
  std::string name;
  char type = 'F';
  int size = 4;
  int count = 1;       // elements; readers take the first
  size_t offset = 0;   // bytes into a record (PCD binary, PLY binary) or into a column (PCD compressed)
};

// True when (type, size) is one a reader can decode: F4 F8, U/I 1 2 4 8.
bool valid_field_type(char type, int size);

// Decodes one scalar at `p` (little-endian unless `big_endian`).
double read_scalar(const unsigned char* p, char type, int size, bool big_endian = false);

// Which field index feeds which attribute; -1 where the file has none. Names are matched the way
// the tools that write them spell them (intensity / reflectivity / scalar_intensity, ring / laser_id).
struct FieldMap {
  int x = -1, y = -1, z = -1, intensity = -1, ring = -1, azimuth = -1;
  static FieldMap from_names(const std::vector<std::string>& names);
  bool has_xyz() const { return x >= 0 && y >= 0 && z >= 0; }
};

// Reading policy shared by every cloud reader.
struct CloudReadOptions {
  // Organised clouds mark missing returns with NaN. false: a NaN coordinate is an error that says
  // so; true: such points are skipped and counted in CloudFileInfo::skipped_non_finite.
  bool skip_non_finite = false;
};

// Builds a PointCloud point by point from decoded field values, applying the shared checks.
class PointAssembler {
 public:
  PointAssembler(const FieldMap& map, const CloudReadOptions& options, std::string file_name);
  // Reserves room, but never more than `limit` points: a lying count cannot force an allocation.
  void reserve(uint64_t points, uint64_t limit);
  // `values` holds one decoded value per field; `index` is the point's position in the file.
  void add(const double* values, uint64_t index);
  PointCloud take();
  uint64_t skipped() const { return skipped_; }

 private:
  FieldMap map_;
  CloudReadOptions options_;
  std::string file_;
  PointCloud cloud_;
  uint64_t skipped_ = 0;
};

// What a reader saw in a file, for `furrow cloud info` and the panels.
struct CloudFileInfo {
  std::string format;    // "pcd", "ply", "kitti"
  std::string encoding;  // "ascii", "binary", "binary_compressed", "binary_little_endian", ...
  std::vector<std::string> fields;  // as named in the file
  uint64_t width = 0, height = 1;   // organised clouds have height > 1
  uint64_t points_in_file = 0;
  uint64_t skipped_non_finite = 0;
};

struct CloudReadResult {
  PointCloud cloud;
  CloudFileInfo info;
};

// Strict whole-token integer parsing for headers: throws furrow::Error("<what> ...") on junk,
// signs where none belong, or values outside [lo, hi].
int64_t parse_header_int(const std::string& token, const std::string& what, int64_t lo, int64_t hi);

}  // namespace furrow::cloud
