// PCD reading and writing; see pcd_io.h. Binary records are little-endian, as PCL writes them
// on x86 and ARM. binary_compressed holds two u32 (compressed, uncompressed size) and an LZF
// block whose contents are field-major (all x, then all y, ...), which is what PCL writes.
#include "core/cloud/pcd_io.h"

#include <lzf.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace furrow::cloud {
namespace {

constexpr size_t kMaxHeaderBytes = 1 << 20;
constexpr int64_t kMaxFields = 4096;
constexpr int64_t kMaxCount = 1 << 20;
constexpr int64_t kMaxDimension = int64_t{1} << 31;  // WIDTH x HEIGHT then fits in 62 bits
// LZF codes a back reference of at most 264 bytes in 3: no valid block expands more than ~88x.
constexpr uint64_t kMaxLzfRatio = 100;

struct Layout {
  std::vector<Field> fields;
  std::vector<std::string> names;
  uint64_t record = 0;  // bytes a point
  uint64_t width = 0, height = 0, points = 0;
  std::string data;
  size_t body = 0;  // offset of the first byte after the DATA line
};

std::vector<std::string> words(std::string_view line) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t s = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > s) out.emplace_back(line.substr(s, i - s));
  }
  return out;
}

Layout parse_header(std::string_view bytes, const std::string& name) {
  auto fail = [&](const std::string& what) { throw Error(name + ": " + what); };
  Layout l;
  std::vector<int64_t> sizes, counts;
  std::vector<char> types;
  int64_t width = -1, height = -1, points = -1;
  size_t pos = 0;
  bool seen_data = false;
  while (!seen_data) {
    if (pos >= bytes.size()) fail("the header ends without a DATA line: not a PCD file, or truncated");
    if (pos > kMaxHeaderBytes) fail("no DATA line in the first 1 MiB: not a PCD file");
    size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    std::string_view line = bytes.substr(pos, eol - pos);
    pos = std::min(eol + 1, bytes.size());
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> w = words(line);
    if (w.empty()) continue;
    const std::string& key = w[0];
    const std::string shown(line.substr(0, 80));
    try {
      auto lists = [&](const char* what) {
        if (static_cast<int64_t>(w.size()) - 1 > kMaxFields)
          fail(std::string(what) + " lists more than " + std::to_string(kMaxFields) + " fields");
      };
      if (key == "VERSION") {
        // ".7", "0.7" (PCL), "0.6"; the layout rules read below are the same.
      } else if (key == "FIELDS") {
        lists("FIELDS");
        l.names.assign(w.begin() + 1, w.end());
      } else if (key == "SIZE") {
        lists("SIZE");
        for (size_t i = 1; i < w.size(); ++i) sizes.push_back(parse_header_int(w[i], "SIZE", 1, 8));
      } else if (key == "TYPE") {
        lists("TYPE");
        for (size_t i = 1; i < w.size(); ++i) types.push_back(w[i].size() == 1 ? w[i][0] : '?');
      } else if (key == "COUNT") {
        lists("COUNT");
        for (size_t i = 1; i < w.size(); ++i) counts.push_back(parse_header_int(w[i], "COUNT", 1, kMaxCount));
      } else if (key == "WIDTH") {
        width = parse_header_int(w.at(1), "WIDTH", 0, kMaxDimension);
      } else if (key == "HEIGHT") {
        height = parse_header_int(w.at(1), "HEIGHT", 0, kMaxDimension);
      } else if (key == "POINTS") {
        points = parse_header_int(w.at(1), "POINTS", 0, kMaxDimension * kMaxDimension);
      } else if (key == "VIEWPOINT") {
      } else if (key == "DATA") {
        l.data = w.size() > 1 ? w[1] : "";
        seen_data = true;
      } else {
        fail("unknown header line '" + shown + "': not a PCD v0.7 file?");
      }
    } catch (const std::out_of_range&) {
      fail("header line '" + shown + "' lacks its value");
    } catch (const Error& e) {
      const std::string m = e.what();
      if (m.rfind(name + ": ", 0) == 0) throw;
      fail("header line '" + shown + "': " + m);
    }
  }
  l.body = pos;
  if (l.names.empty()) fail("no FIELDS line in the header");
  const size_t n = l.names.size();
  if (sizes.size() != n || types.size() != n)
    fail("FIELDS lists " + std::to_string(n) + " fields but SIZE has " + std::to_string(sizes.size()) + " and TYPE " +
         std::to_string(types.size()) + ": the header is inconsistent");
  if (counts.empty()) counts.assign(n, 1);
  if (counts.size() != n) fail("COUNT does not list one count per field: the header is inconsistent");
  if (width < 0 || height < 0) fail("the header lacks WIDTH or HEIGHT");
  const uint64_t wh = static_cast<uint64_t>(width) * static_cast<uint64_t>(height);  // each <= 2^31: no overflow
  if (points < 0) points = static_cast<int64_t>(wh);
  if (static_cast<uint64_t>(points) != wh)
    fail("POINTS " + std::to_string(points) + " differs from WIDTH x HEIGHT = " + std::to_string(wh));
  l.width = static_cast<uint64_t>(width);
  l.height = static_cast<uint64_t>(height);
  l.points = static_cast<uint64_t>(points);
  for (size_t i = 0; i < n; ++i) {
    Field f{l.names[i], types[i], static_cast<int>(sizes[i]), static_cast<int>(counts[i]), l.record};
    if (!valid_field_type(f.type, f.size))
      fail("field '" + f.name + "' has TYPE " + std::string(1, f.type) + " with SIZE " + std::to_string(f.size) +
           ": expected F (4 or 8), U or I (1, 2, 4 or 8)");
    l.record += static_cast<uint64_t>(f.size) * static_cast<uint64_t>(f.count);  // <= 4096 * 8 * 2^20
    l.fields.push_back(f);
  }
  if (!FieldMap::from_names(l.names).has_xyz())
    fail("fields x, y and z are required; this file has " + std::to_string(n) + " fields without all three");
  return l;
}

std::string count_text(uint64_t points, uint64_t record) {
  return std::to_string(points) + " points of " + std::to_string(record) + " bytes";
}

void read_ascii(std::string_view bytes, const Layout& l, const std::string& name, PointAssembler& out) {
  uint64_t tokens_per_point = 0;
  for (const Field& f : l.fields) tokens_per_point += static_cast<uint64_t>(f.count);
  const uint64_t available = bytes.size() - l.body;
  // Each value takes at least one character and one separator.
  if (l.points > 0 && l.points > (available + 1) / (2 * tokens_per_point))
    throw Error(name + ": the header promises " + std::to_string(l.points) + " points but the ASCII data has only " +
                std::to_string(available) + " bytes: file truncated, or POINTS wrong?");
  out.reserve(l.points, l.points);
  const char* p = bytes.data() + l.body;
  const char* end = bytes.data() + bytes.size();
  std::vector<double> values(l.fields.size());
  for (uint64_t n = 0; n < l.points; ++n) {
    for (size_t f = 0; f < l.fields.size(); ++f) {
      for (int c = 0; c < l.fields[f].count; ++c) {
        while (p < end && (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')) ++p;
        if (p == end)
          throw Error(name + ": ASCII data ends after " + std::to_string(n) + " of " + std::to_string(l.points) +
                      " points");
        const char* s = p;
        while (p < end && *p != ' ' && *p != '\t' && *p != '\n' && *p != '\r') ++p;
        double v = 0;
        const char* t = s;
        if (t < p && *t == '+') ++t;  // from_chars takes no leading '+'
        const auto r = std::from_chars(t, p, v);
        if (r.ec == std::errc::result_out_of_range) {
          v = std::numeric_limits<double>::infinity();
        } else if (r.ec != std::errc() || r.ptr != p) {
          throw Error(name + ": point " + std::to_string(n) + " field '" + l.fields[f].name + "' is not a number: '" +
                      std::string(s, static_cast<size_t>(std::min<ptrdiff_t>(p - s, 40))) + "'");
        }
        if (c == 0) values[f] = v;
      }
    }
    out.add(values.data(), n);
  }
}

void read_binary(std::string_view bytes, const Layout& l, const std::string& name, PointAssembler& out) {
  const uint64_t available = bytes.size() - l.body;
  if (l.record == 0 || l.points > available / l.record)
    throw Error(name + ": binary data holds " + std::to_string(available) + " bytes, the header promises " +
                count_text(l.points, l.record) + ": file truncated, or POINTS wrong?");
  out.reserve(l.points, l.points);
  const auto* base = reinterpret_cast<const unsigned char*>(bytes.data() + l.body);
  std::vector<double> values(l.fields.size());
  for (uint64_t n = 0; n < l.points; ++n) {
    const unsigned char* rec = base + n * l.record;
    for (size_t f = 0; f < l.fields.size(); ++f)
      values[f] = read_scalar(rec + l.fields[f].offset, l.fields[f].type, l.fields[f].size);
    out.add(values.data(), n);
  }
}

void read_compressed(std::string_view bytes, const Layout& l, const std::string& name, PointAssembler& out) {
  const uint64_t available = bytes.size() - l.body;
  if (available < 8) throw Error(name + ": binary_compressed data lacks its 8-byte size header: file truncated");
  uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, bytes.data() + l.body, 4);
  std::memcpy(&uncompressed, bytes.data() + l.body + 4, 4);
  if (compressed > available - 8)
    throw Error(name + ": the compressed block claims " + std::to_string(compressed) + " bytes, the file holds " +
                std::to_string(available - 8) + ": file truncated?");
  if (l.record == 0 || l.points > std::numeric_limits<uint32_t>::max() / l.record ||
      uncompressed != l.points * l.record)
    throw Error(name + ": the compressed block unpacks to " + std::to_string(uncompressed) + " bytes, the header promises " +
                count_text(l.points, l.record) + ": the header lies or the file is damaged");
  if (uncompressed > kMaxLzfRatio * compressed + 64)
    throw Error(name + ": the compressed block of " + std::to_string(compressed) + " bytes cannot unpack to " +
                std::to_string(uncompressed) + " (LZF expands at most ~90x): the header lies");
  std::vector<unsigned char> plain(uncompressed);
  if (uncompressed > 0) {
    const unsigned got = lzf_decompress(bytes.data() + l.body + 8, compressed, plain.data(), uncompressed);
    if (got != uncompressed)
      throw Error(name + ": the LZF block is damaged (unpacked " + std::to_string(got) + " of " +
                  std::to_string(uncompressed) + " bytes)");
  }
  out.reserve(l.points, l.points);
  // Field-major: field f's column starts after all points of the fields before it.
  std::vector<uint64_t> column(l.fields.size());
  uint64_t start = 0;
  for (size_t f = 0; f < l.fields.size(); ++f) {
    column[f] = start;
    start += l.points * static_cast<uint64_t>(l.fields[f].size) * static_cast<uint64_t>(l.fields[f].count);
  }
  std::vector<double> values(l.fields.size());
  for (uint64_t n = 0; n < l.points; ++n) {
    for (size_t f = 0; f < l.fields.size(); ++f) {
      const Field& fd = l.fields[f];
      const uint64_t stride = static_cast<uint64_t>(fd.size) * static_cast<uint64_t>(fd.count);
      values[f] = read_scalar(plain.data() + column[f] + n * stride, fd.type, fd.size);
    }
    out.add(values.data(), n);
  }
}

// The fields a writer emits for `cloud`, in file order.
std::vector<Field> written_fields(const PointCloud& cloud) {
  std::vector<Field> f = {{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}};
  if (cloud.has_intensity) f.push_back({"intensity", 'F', 4});
  if (cloud.has_ring) f.push_back({"ring", 'U', 2});
  if (cloud.has_azimuth) f.push_back({"azimuth", 'F', 4});
  size_t off = 0;
  for (Field& x : f) {
    x.offset = off;
    off += static_cast<size_t>(x.size);
  }
  return f;
}

// Copies the field `name` of point `p` into `dst` as the field's binary type.
void put_field(const LidarPoint& p, const Field& f, unsigned char* dst) {
  if (f.name == "ring") {
    std::memcpy(dst, &p.ring, 2);
    return;
  }
  const float v = f.name == "x" ? p.x : f.name == "y" ? p.y : f.name == "z" ? p.z : f.name == "intensity" ? p.intensity
                                                                                                         : p.azimuth_deg;
  std::memcpy(dst, &v, 4);
}

}  // namespace

std::string encode_pcd(const PointCloud& cloud, PcdData data) {
  const std::vector<Field> fields = written_fields(cloud);
  size_t record = 0;
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format (written by Furrow)\nVERSION 0.7\nFIELDS";
  for (const Field& f : fields) h << ' ' << f.name;
  h << "\nSIZE";
  for (const Field& f : fields) h << ' ' << f.size, record += static_cast<size_t>(f.size);
  h << "\nTYPE";
  for (const Field& f : fields) h << ' ' << f.type;
  h << "\nCOUNT";
  for (size_t i = 0; i < fields.size(); ++i) h << " 1";
  h << "\nWIDTH " << cloud.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << cloud.size() << "\nDATA "
    << (data == PcdData::Ascii ? "ascii" : data == PcdData::Binary ? "binary" : "binary_compressed") << "\n";
  std::string out = h.str();
  if (data == PcdData::Ascii) {
    char buf[64];
    for (const LidarPoint& p : cloud.points) {
      for (size_t i = 0; i < fields.size(); ++i) {
        const Field& f = fields[i];
        if (f.name == "ring") {
          std::snprintf(buf, sizeof buf, "%u", static_cast<unsigned>(p.ring));
        } else {
          float v;
          put_field(p, f, reinterpret_cast<unsigned char*>(&v));
          std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));  // 9 digits: floats round-trip
        }
        if (i) out += ' ';
        out += buf;
      }
      out += '\n';
    }
    return out;
  }
  if (data == PcdData::Binary) {
    const size_t header = out.size();
    out.resize(header + record * cloud.size());
    auto* dst = reinterpret_cast<unsigned char*>(out.data() + header);
    for (const LidarPoint& p : cloud.points) {
      for (const Field& f : fields) put_field(p, f, dst + f.offset);
      dst += record;
    }
    return out;
  }
  const uint64_t plain_size = static_cast<uint64_t>(record) * cloud.size();
  require(plain_size <= std::numeric_limits<uint32_t>::max() / 2,
          "a binary_compressed PCD holds at most 2 GiB of points; write this cloud as binary");
  std::vector<unsigned char> plain(plain_size);
  size_t column = 0;
  for (const Field& f : fields) {
    for (size_t n = 0; n < cloud.size(); ++n) put_field(cloud.points[n], f, plain.data() + column + n * f.size);
    column += cloud.size() * static_cast<size_t>(f.size);
  }
  std::vector<unsigned char> packed(plain_size + plain_size / 2 + 64);
  uint32_t compressed = 0;
  if (plain_size > 0) {
    compressed = lzf_compress(plain.data(), static_cast<unsigned>(plain_size), packed.data(),
                              static_cast<unsigned>(packed.size()));
    require(compressed > 0, "LZF compression of the cloud failed");
  }
  const uint32_t sizes[2] = {compressed, static_cast<uint32_t>(plain_size)};
  out.append(reinterpret_cast<const char*>(sizes), sizeof sizes);
  out.append(reinterpret_cast<const char*>(packed.data()), compressed);
  return out;
}

void write_pcd(const std::filesystem::path& path, const PointCloud& cloud, PcdData data) {
  io::write_file_atomic(path, encode_pcd(cloud, data));
}

CloudReadResult decode_pcd_file(std::string_view bytes, const std::string& name, const CloudReadOptions& options) {
  const Layout l = parse_header(bytes, name);
  PointAssembler out(FieldMap::from_names(l.names), options, name);
  if (l.data == "ascii") read_ascii(bytes, l, name, out);
  else if (l.data == "binary") read_binary(bytes, l, name, out);
  else if (l.data == "binary_compressed") read_compressed(bytes, l, name, out);
  else throw Error(name + ": unknown DATA type '" + l.data.substr(0, 40) + "' (expected ascii, binary or binary_compressed)");
  CloudReadResult r;
  r.info.format = "pcd";
  r.info.encoding = l.data;
  r.info.fields = l.names;
  r.info.width = l.width;
  r.info.height = l.height;
  r.info.points_in_file = l.points;
  r.info.skipped_non_finite = out.skipped();
  r.cloud = out.take();
  return r;
}

PointCloud decode_pcd(std::string_view bytes, const std::string& name) { return decode_pcd_file(bytes, name).cloud; }

PointCloud read_pcd(const std::filesystem::path& path) { return decode_pcd(io::read_file(path), path.string()); }

}  // namespace furrow::cloud
