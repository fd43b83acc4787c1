// PLY reading and writing; see ply_io.h.
#include "core/cloud/ply_io.h"

#include <charconv>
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
constexpr int64_t kMaxCount = int64_t{1} << 50;
constexpr size_t kMaxProperties = 4096;

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Field> properties;
  bool has_list = false;
  uint64_t record = 0;
};

// PLY type names, old and new spellings, to (type, size).
bool ply_type(const std::string& t, char& type, int& size) {
  struct Entry {
    const char* name;
    char type;
    int size;
  };
  static constexpr Entry kTypes[] = {{"char", 'I', 1},   {"int8", 'I', 1},    {"uchar", 'U', 1},  {"uint8", 'U', 1},
                                     {"short", 'I', 2},  {"int16", 'I', 2},   {"ushort", 'U', 2}, {"uint16", 'U', 2},
                                     {"int", 'I', 4},    {"int32", 'I', 4},   {"uint", 'U', 4},   {"uint32", 'U', 4},
                                     {"float", 'F', 4},  {"float32", 'F', 4}, {"double", 'F', 8}, {"float64", 'F', 8}};
  for (const Entry& e : kTypes)
    if (t == e.name) {
      type = e.type;
      size = e.size;
      return true;
    }
  return false;
}

std::vector<std::string> words(std::string_view line) {
  std::vector<std::string> out;
  std::istringstream s{std::string(line)};
  std::string w;
  while (s >> w) out.push_back(w);
  return out;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

}  // namespace

CloudReadResult decode_ply(std::string_view bytes, const std::string& name, const CloudReadOptions& options) {
  auto fail = [&](const std::string& what) { throw Error(name + ": " + what); };
  if (bytes.substr(0, 3) != "ply") fail("does not start with 'ply': not a PLY file");
  std::string format;
  std::vector<Element> elements;
  size_t pos = 0;
  bool ended = false;
  bool first = true;
  while (!ended) {
    if (pos >= bytes.size()) fail("the header has no end_header line: truncated, or not a PLY file");
    if (pos > kMaxHeaderBytes) fail("no end_header in the first 1 MiB: not a PLY file");
    size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    std::string_view line = bytes.substr(pos, eol - pos);
    pos = std::min(eol + 1, bytes.size());
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (first) {
      first = false;
      continue;  // "ply"
    }
    const std::vector<std::string> w = words(line);
    if (w.empty()) continue;
    const std::string shown(line.substr(0, 80));
    if (w[0] == "format") {
      if (w.size() < 2) fail("'format' line without a format");
      format = w[1];
    } else if (w[0] == "comment" || w[0] == "obj_info") {
    } else if (w[0] == "element") {
      if (w.size() != 3) fail("malformed element line '" + shown + "'");
      Element e;
      e.name = w[1];
      try {
        e.count = static_cast<uint64_t>(parse_header_int(w[2], "element count", 0, kMaxCount));
      } catch (const Error& err) {
        fail(err.what());
      }
      elements.push_back(e);
    } else if (w[0] == "property") {
      if (elements.empty()) fail("a property line before any element line");
      Element& e = elements.back();
      if (e.properties.size() >= kMaxProperties) fail("element '" + e.name + "' has too many properties");
      if (w.size() >= 2 && w[1] == "list") {
        e.has_list = true;
        e.properties.push_back({w.size() > 4 ? w[4] : "list", 'U', 0});
        continue;
      }
      Field f;
      if (w.size() != 3 || !ply_type(w[1], f.type, f.size)) fail("malformed property line '" + shown + "'");
      f.name = w[2];
      f.offset = e.record;
      e.record += static_cast<uint64_t>(f.size);
      e.properties.push_back(f);
    } else if (w[0] == "end_header") {
      ended = true;
    } else {
      fail("unknown header line '" + shown + "'");
    }
  }
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  if (!ascii && !big && format != "binary_little_endian")
    fail("format '" + format + "' is not ascii, binary_little_endian or binary_big_endian");

  size_t vi = elements.size();
  for (size_t i = 0; i < elements.size(); ++i)
    if (elements[i].name == "vertex") {
      vi = i;
      break;
    }
  if (vi == elements.size()) fail("no 'element vertex': the file holds no points");
  const Element& v = elements[vi];
  if (v.has_list) fail("the vertex element has a list property: not a point cloud Furrow can read");
  std::vector<std::string> names;
  for (const Field& f : v.properties) names.push_back(f.name);
  const FieldMap map = FieldMap::from_names(names);
  if (!map.has_xyz()) fail("the vertex element lacks one of the properties x, y and z");

  // Skip the elements before the vertices.
  for (size_t i = 0; i < vi; ++i) {
    const Element& e = elements[i];
    if (e.has_list) fail("element '" + e.name + "' with list properties comes before the vertices: not supported");
    if (ascii) {
      for (uint64_t k = 0; k < e.count; ++k) {
        const size_t eol = bytes.find('\n', pos);
        if (eol == std::string_view::npos) fail("the file ends inside element '" + e.name + "'");
        pos = eol + 1;
      }
    } else {
      if (e.record > 0 && e.count > (bytes.size() - pos) / e.record) fail("the file ends inside element '" + e.name + "'");
      pos += static_cast<size_t>(e.count * e.record);
    }
  }

  PointAssembler out(map, options, name);
  std::vector<double> values(v.properties.size());
  if (ascii) {
    // Each value takes at least one character and one separator.
    if (v.count > 0 && v.count > (bytes.size() - pos + 1) / (2 * v.properties.size()))
      fail("the header promises " + std::to_string(v.count) + " vertices but the data has only " +
           std::to_string(bytes.size() - pos) + " bytes: file truncated?");
    out.reserve(v.count, v.count);
    const char* p = bytes.data() + pos;
    const char* end = bytes.data() + bytes.size();
    for (uint64_t n = 0; n < v.count; ++n) {
      for (size_t f = 0; f < v.properties.size(); ++f) {
        while (p < end && is_space(*p)) ++p;
        if (p == end) fail("ASCII data ends after " + std::to_string(n) + " of " + std::to_string(v.count) + " vertices");
        const char* s = p;
        while (p < end && !is_space(*p)) ++p;
        const char* t = s;
        if (*t == '+') ++t;
        const auto r = std::from_chars(t, p, values[f]);
        if (r.ec == std::errc::result_out_of_range) values[f] = std::numeric_limits<double>::infinity();
        else if (r.ec != std::errc() || r.ptr != p)
          fail("vertex " + std::to_string(n) + " property '" + v.properties[f].name + "' is not a number: '" +
               std::string(s, static_cast<size_t>(std::min<ptrdiff_t>(p - s, 40))) + "'");
      }
      out.add(values.data(), n);
    }
  } else {
    const uint64_t left = bytes.size() - pos;
    if (v.record == 0 || v.count > left / v.record)
      fail("binary data holds " + std::to_string(left) + " bytes, the header promises " + std::to_string(v.count) +
           " vertices of " + std::to_string(v.record) + " bytes: file truncated?");
    out.reserve(v.count, v.count);
    const auto* base = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
    for (uint64_t n = 0; n < v.count; ++n) {
      for (size_t f = 0; f < v.properties.size(); ++f) {
        const Field& fd = v.properties[f];
        values[f] = read_scalar(base + n * v.record + fd.offset, fd.type, fd.size, big);
      }
      out.add(values.data(), n);
    }
  }
  CloudReadResult r;
  r.info.format = "ply";
  r.info.encoding = format;
  r.info.fields = names;
  r.info.width = v.count;
  r.info.points_in_file = v.count;
  r.info.skipped_non_finite = out.skipped();
  r.cloud = out.take();
  return r;
}

std::string encode_ply(const PointCloud& cloud, PlyFormat format) {
  std::ostringstream h;
  h << "ply\nformat " << (format == PlyFormat::Ascii ? "ascii" : "binary_little_endian")
    << " 1.0\ncomment written by Furrow\nelement vertex " << cloud.size()
    << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (cloud.has_intensity) h << "property float intensity\n";
  if (cloud.has_ring) h << "property ushort ring\n";
  if (cloud.has_azimuth) h << "property float azimuth\n";
  h << "end_header\n";
  std::string out = h.str();
  char buf[128];
  for (const LidarPoint& p : cloud.points) {
    if (format == PlyFormat::Ascii) {
      int n = std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g", double(p.x), double(p.y), double(p.z));
      out.append(buf, static_cast<size_t>(n));
      if (cloud.has_intensity) out.append(buf, static_cast<size_t>(std::snprintf(buf, sizeof buf, " %.9g", double(p.intensity))));
      if (cloud.has_ring) out.append(buf, static_cast<size_t>(std::snprintf(buf, sizeof buf, " %u", unsigned(p.ring))));
      if (cloud.has_azimuth) out.append(buf, static_cast<size_t>(std::snprintf(buf, sizeof buf, " %.9g", double(p.azimuth_deg))));
      out += '\n';
    } else {
      auto put = [&](const void* src, size_t n) { out.append(static_cast<const char*>(src), n); };
      put(&p.x, 4);
      put(&p.y, 4);
      put(&p.z, 4);
      if (cloud.has_intensity) put(&p.intensity, 4);
      if (cloud.has_ring) put(&p.ring, 2);
      if (cloud.has_azimuth) put(&p.azimuth_deg, 4);
    }
  }
  return out;
}

void write_ply(const std::filesystem::path& path, const PointCloud& cloud, PlyFormat format) {
  io::write_file_atomic(path, encode_ply(cloud, format));
}

}  // namespace furrow::cloud
