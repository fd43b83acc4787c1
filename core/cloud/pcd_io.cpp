// PCD reading and writing. Binary data is little-endian packed records, as PCL writes on x86
// and ARM; binary_compressed (LZF) is refused with advice rather than half-supported.
#include "core/cloud/pcd_io.h"

#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace furrow::cloud {

std::string encode_pcd(const PointCloud& cloud) {
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format (written by Furrow)\n"
    << "VERSION 0.7\n"
    << "FIELDS x y z intensity ring azimuth\n"
    << "SIZE 4 4 4 4 2 4\n"
    << "TYPE F F F F U F\n"
    << "COUNT 1 1 1 1 1 1\n"
    << "WIDTH " << cloud.size() << "\n"
    << "HEIGHT 1\n"
    << "VIEWPOINT 0 0 0 1 0 0 0\n"
    << "POINTS " << cloud.size() << "\n"
    << "DATA binary\n";
  std::string out = h.str();
  constexpr size_t kRecord = 22;
  const size_t header = out.size();
  out.resize(header + kRecord * cloud.size());
  char* p = out.data() + header;
  for (const LidarPoint& q : cloud.points) {
    std::memcpy(p + 0, &q.x, 4);
    std::memcpy(p + 4, &q.y, 4);
    std::memcpy(p + 8, &q.z, 4);
    std::memcpy(p + 12, &q.intensity, 4);
    std::memcpy(p + 16, &q.ring, 2);
    std::memcpy(p + 18, &q.azimuth_deg, 4);
    p += kRecord;
  }
  return out;
}

void write_pcd(const std::filesystem::path& path, const PointCloud& cloud) {
  io::write_file_atomic(path, encode_pcd(cloud));
}

namespace {

struct Field {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  size_t offset = 0;  // bytes into a binary record
};

double read_value(const char* p, const Field& f) {
  switch (f.type) {
    case 'F':
      if (f.size == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      } else {
        double v;
        std::memcpy(&v, p, 8);
        return v;
      }
    case 'U': {
      std::uint64_t v = 0;
      std::memcpy(&v, p, static_cast<size_t>(f.size));
      return static_cast<double>(v);
    }
    default: {  // 'I'
      if (f.size == 1) return static_cast<std::int8_t>(*p);
      if (f.size == 2) {
        std::int16_t v;
        std::memcpy(&v, p, 2);
        return v;
      }
      if (f.size == 4) {
        std::int32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
      std::int64_t v;
      std::memcpy(&v, p, 8);
      return static_cast<double>(v);
    }
  }
}

std::vector<std::string> split(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> out;
  std::string w;
  while (s >> w) out.push_back(w);
  return out;
}

}  // namespace

PointCloud decode_pcd(const std::string& bytes, const std::string& name) {
  auto fail = [&](const std::string& what) { throw Error(name + ": " + what); };
  std::vector<Field> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  long long width = -1, height = -1, points = -1;
  std::string data;
  size_t pos = 0;
  while (pos < bytes.size()) {
    const size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) fail("header ends without a DATA line: not a PCD file, or truncated");
    std::string line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> w = split(line);
    if (w.empty()) continue;
    const std::string& key = w[0];
    try {
      if (key == "VERSION") {
      } else if (key == "FIELDS") {
        for (size_t i = 1; i < w.size(); ++i) fields.push_back({w[i]});
      } else if (key == "SIZE") {
        for (size_t i = 1; i < w.size(); ++i) sizes.push_back(std::stoi(w[i]));
      } else if (key == "TYPE") {
        for (size_t i = 1; i < w.size(); ++i) types.push_back(w[i].size() == 1 ? w[i][0] : '?');
      } else if (key == "COUNT") {
        for (size_t i = 1; i < w.size(); ++i) counts.push_back(std::stoi(w[i]));
      } else if (key == "WIDTH") {
        width = std::stoll(w.at(1));
      } else if (key == "HEIGHT") {
        height = std::stoll(w.at(1));
      } else if (key == "POINTS") {
        points = std::stoll(w.at(1));
      } else if (key == "VIEWPOINT") {
      } else if (key == "DATA") {
        data = w.size() > 1 ? w[1] : "";
        break;
      } else {
        fail("unknown header line '" + line + "': not a PCD v0.7 file?");
      }
    } catch (const std::logic_error&) {
      fail("header line '" + line + "' has a malformed number");
    }
  }
  if (data.empty()) fail("no DATA line in the header: not a PCD file, or truncated");
  if (fields.empty()) fail("no FIELDS line in the header");
  if (sizes.size() != fields.size() || types.size() != fields.size())
    fail("FIELDS lists " + std::to_string(fields.size()) + " fields but SIZE has " + std::to_string(sizes.size()) +
         " and TYPE " + std::to_string(types.size()) + ": the header is inconsistent");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) fail("COUNT does not list one count per field");
  if (width < 0 || height < 0) fail("header lacks WIDTH or HEIGHT");
  if (points < 0) points = width * height;
  if (points != width * height)
    fail("POINTS " + std::to_string(points) + " differs from WIDTH x HEIGHT = " + std::to_string(width * height));
  size_t record = 0;
  int ix = -1, iy = -1, iz = -1, ii = -1, ir = -1, ia = -1;
  for (size_t i = 0; i < fields.size(); ++i) {
    Field& f = fields[i];
    f.size = sizes[i];
    f.type = types[i];
    f.count = counts[i];
    if (f.type != 'F' && f.type != 'U' && f.type != 'I') fail("field '" + f.name + "' has TYPE other than F, U or I");
    const bool ok_size = f.type == 'F' ? (f.size == 4 || f.size == 8) : (f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8);
    if (!ok_size) fail("field '" + f.name + "' has an impossible SIZE " + std::to_string(f.size));
    if (f.count < 1) fail("field '" + f.name + "' has COUNT < 1");
    f.offset = record;
    record += static_cast<size_t>(f.size * f.count);
    const int idx = static_cast<int>(i);
    if (f.name == "x") ix = idx;
    if (f.name == "y") iy = idx;
    if (f.name == "z") iz = idx;
    if (f.name == "intensity" || f.name == "reflectivity") ii = idx;
    if (f.name == "ring") ir = idx;
    if (f.name == "azimuth") ia = idx;
  }
  if (ix < 0 || iy < 0 || iz < 0) fail("fields x, y and z are required; this file has none or only some of them");

  PointCloud cloud;
  cloud.has_intensity = ii >= 0;
  cloud.has_ring = ir >= 0;
  cloud.has_azimuth = ia >= 0;
  cloud.points.resize(static_cast<size_t>(points));
  std::vector<double> values(fields.size());
  auto store = [&](size_t n) {
    LidarPoint& p = cloud.points[n];
    const double x = values[static_cast<size_t>(ix)], y = values[static_cast<size_t>(iy)],
                 z = values[static_cast<size_t>(iz)];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      fail("point " + std::to_string(n) +
           " has a NaN or infinite coordinate (an organised cloud with missing returns?): remove NaNs before loading");
    p.x = static_cast<float>(x);
    p.y = static_cast<float>(y);
    p.z = static_cast<float>(z);
    if (ii >= 0) p.intensity = static_cast<float>(values[static_cast<size_t>(ii)]);
    if (ir >= 0) p.ring = static_cast<std::uint16_t>(values[static_cast<size_t>(ir)]);
    if (ia >= 0) p.azimuth_deg = static_cast<float>(values[static_cast<size_t>(ia)]);
  };

  if (data == "ascii") {
    std::istringstream in(bytes.substr(pos));
    for (size_t n = 0; n < static_cast<size_t>(points); ++n) {
      for (size_t f = 0; f < fields.size(); ++f) {
        for (int c = 0; c < fields[f].count; ++c) {
          std::string token;
          if (!(in >> token))
            fail("ASCII data ends after " + std::to_string(n) + " of " + std::to_string(points) + " points");
          double v = 0;
          if (token == "nan" || token == "NaN" || token == "-nan") {
            v = std::nan("");
          } else {
            try {
              v = std::stod(token);
            } catch (const std::logic_error&) {
              fail("point " + std::to_string(n) + " field '" + fields[f].name + "' is not a number: '" + token + "'");
            }
          }
          if (c == 0) values[f] = v;
        }
      }
      store(n);
    }
  } else if (data == "binary") {
    const size_t need = record * static_cast<size_t>(points);
    if (bytes.size() - pos < need)
      fail("binary data holds " + std::to_string(bytes.size() - pos) + " bytes, the header promises " +
           std::to_string(need) + " (" + std::to_string(points) + " points of " + std::to_string(record) +
           " bytes): file truncated?");
    const char* base = bytes.data() + pos;
    for (size_t n = 0; n < static_cast<size_t>(points); ++n) {
      const char* rec = base + n * record;
      for (size_t f = 0; f < fields.size(); ++f) values[f] = read_value(rec + fields[f].offset, fields[f]);
      store(n);
    }
  } else if (data == "binary_compressed") {
    fail("binary_compressed PCDs are not supported: convert with `pcl_convert_pcd_ascii_binary in.pcd out.pcd 1`");
  } else {
    fail("unknown DATA type '" + data + "' (expected ascii or binary)");
  }
  return cloud;
}

PointCloud read_pcd(const std::filesystem::path& path) { return decode_pcd(io::read_file(path), path.string()); }

}  // namespace furrow::cloud
