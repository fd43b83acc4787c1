// Shared field decoding and point checks for the cloud readers; see cloud_fields.h.
#include "core/cloud/cloud_fields.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/util/error.h"

namespace furrow::cloud {

bool valid_field_type(char type, int size) {
  if (type == 'F') return size == 4 || size == 8;
  if (type == 'U' || type == 'I') return size == 1 || size == 2 || size == 4 || size == 8;
  return false;
}

double read_scalar(const unsigned char* p, char type, int size, bool big_endian) {
  unsigned char b[8];
  for (int i = 0; i < size; ++i) b[i] = big_endian ? p[size - 1 - i] : p[i];
  if (type == 'F') {
    if (size == 4) {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    double v;
    std::memcpy(&v, b, 8);
    return v;
  }
  uint64_t u = 0;
  std::memcpy(&u, b, static_cast<size_t>(size));  // little-endian host (x86, ARM)
  if (type == 'U') return static_cast<double>(u);
  const int bits = 8 * size;
  if (bits < 64 && (u >> (bits - 1)) & 1u) u |= ~uint64_t{0} << bits;  // sign-extend
  return static_cast<double>(static_cast<int64_t>(u));
}

FieldMap FieldMap::from_names(const std::vector<std::string>& names) {
  FieldMap m;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    const int idx = static_cast<int>(i);
    auto take = [&](int& slot) {
      if (slot < 0) slot = idx;  // the first of duplicate names wins, as PCL does
    };
    if (n == "x") take(m.x);
    else if (n == "y") take(m.y);
    else if (n == "z") take(m.z);
    else if (n == "intensity" || n == "reflectivity" || n == "scalar_intensity" || n == "scalar_Intensity") take(m.intensity);
    else if (n == "ring" || n == "laser_id" || n == "scalar_ring") take(m.ring);
    else if (n == "azimuth") take(m.azimuth);
  }
  return m;
}

PointAssembler::PointAssembler(const FieldMap& map, const CloudReadOptions& options, std::string file_name)
    : map_(map), options_(options), file_(std::move(file_name)) {
  cloud_.has_intensity = map.intensity >= 0;
  cloud_.has_ring = map.ring >= 0;
  cloud_.has_azimuth = map.azimuth >= 0;
}

void PointAssembler::reserve(uint64_t points, uint64_t limit) {
  cloud_.points.reserve(static_cast<size_t>(std::min(points, limit)));
}

void PointAssembler::add(const double* v, uint64_t index) {
  const double x = v[map_.x], y = v[map_.y], z = v[map_.z];
  const double intensity = map_.intensity >= 0 ? v[map_.intensity] : 0.0;
  const double azimuth = map_.azimuth >= 0 ? v[map_.azimuth] : 0.0;
  // float range too: a finite double of 1e300 would become inf on the way in.
  auto finite_float = [](double d) { return std::isfinite(d) && std::abs(d) <= 3.0e38; };
  if (!finite_float(x) || !finite_float(y) || !finite_float(z) || !finite_float(intensity) || !finite_float(azimuth)) {
    if (options_.skip_non_finite) {
      ++skipped_;
      return;
    }
    throw Error(file_ + ": point " + std::to_string(index) +
                " has a NaN or infinite value (an organised cloud with missing returns?): remove NaNs first, "
                "or read with skip_non_finite (`--skip-nan` on the command line)");
  }
  LidarPoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.z = static_cast<float>(z);
  p.intensity = static_cast<float>(intensity);
  p.azimuth_deg = static_cast<float>(azimuth);
  if (map_.ring >= 0) {
    const double r = v[map_.ring];
    if (!(r >= 0 && r <= 65535 && r == std::floor(r)))
      throw Error(file_ + ": point " + std::to_string(index) + " has ring " + std::to_string(r) +
                  ": a ring must be a whole number from 0 to 65535");
    p.ring = static_cast<std::uint16_t>(r);
  }
  cloud_.points.push_back(p);
}

PointCloud PointAssembler::take() { return std::move(cloud_); }

int64_t parse_header_int(const std::string& token, const std::string& what, int64_t lo, int64_t hi) {
  // At most 18 digits: every such value fits in int64 without overflow while accumulating.
  size_t i = (!token.empty() && (token[0] == '-' || token[0] == '+')) ? 1 : 0;
  bool ok = i < token.size() && token.size() - i <= 18;
  int64_t v = 0;
  for (; ok && i < token.size(); ++i) {
    if (token[i] < '0' || token[i] > '9') ok = false;
    else v = v * 10 + (token[i] - '0');
  }
  if (!ok) throw Error(what + " '" + token.substr(0, 40) + "' is not a whole number of at most 18 digits");
  if (token[0] == '-') v = -v;
  if (v < lo || v > hi)
    throw Error(what + " " + token + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

}  // namespace furrow::cloud
