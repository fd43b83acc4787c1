// Extrinsic files; see extrinsic_file.h. YAML and JSON go through the typed, hostile-input
// readers (yaml_fields.h, json_fields.h); TF and URDF are short enough to parse by hand.
#include "core/io/extrinsic_file.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <Eigen/Geometry>

#include "core/io/atomic_file.h"
#include "core/io/calibration_check.h"
#include "core/io/json_fields.h"
#include "core/io/yaml_fields.h"
#include "core/util/error.h"

namespace furrow::io {
namespace {

constexpr double kMaxTranslationM = 1000;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// Frame names end up in XML and on a command line: letters, digits and _ / - . only.
std::string checked_frame(const std::string& name, const std::string& source) {
  require(!name.empty() && name.size() <= 128, "'" + source + "': a frame name must have 1 to 128 characters");
  for (char c : name)
    require(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '-' || c == '.',
            "'" + source + "': frame name '" + name.substr(0, 40) + "' may hold only letters, digits and _ / - .");
  return name;
}

void validate(const ExtrinsicRecord& r, const std::string& source) {
  require_rotation(r.camera_from_lidar.cv_rotation(), "camera_from_lidar rotation", source);
  const Eigen::Vector3d& t = r.camera_from_lidar.translation;
  for (int i = 0; i < 3; ++i)
    require(std::isfinite(t(i)) && std::abs(t(i)) <= kMaxTranslationM,
            "'" + source + "': camera_from_lidar translation " + num(t(i)) + " m is not a finite distance under 1 km");
  if (r.sigma)
    for (double s : *r.sigma)
      require(std::isfinite(s) && (s >= 0 || s == -1),
              "'" + source + "': a 1-sigma value is " + num(s) + ": it must be finite and >= 0 (-1: unconstrained)");
  require(std::isfinite(r.lidar_range_offset_m) && std::abs(r.lidar_range_offset_m) < 10,
          "'" + source + "': lidar_range_offset_m must be a finite offset under 10 m");
  checked_frame(r.parent_frame, source);
  checked_frame(r.child_frame, source);
}

camera::Pose pose_from_rows(const std::vector<double>& m, const std::string& source) {
  require(m.size() == 16, "'" + source + "': camera_from_lidar must hold 16 numbers (4x4), found " + std::to_string(m.size()));
  require(m[12] == 0 && m[13] == 0 && m[14] == 0 && m[15] == 1,
          "'" + source + "': the last row of camera_from_lidar must be 0 0 0 1");
  Eigen::Matrix4d t;
  for (int i = 0; i < 16; ++i) t(i / 4, i % 4) = m[static_cast<size_t>(i)];
  return camera::Pose::from_matrix(t);
}

std::vector<double> rows_of(const camera::Pose& p) {
  const Eigen::Matrix4d m = p.matrix();
  std::vector<double> v;
  for (int i = 0; i < 16; ++i) v.push_back(m(i / 4, i % 4));
  return v;
}

Eigen::Vector3d rpy_of(const Eigen::Matrix3d& r) {
  // URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Matrix3d from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::vector<double> parse_numbers(const std::string& text, size_t want, const std::string& what, const std::string& source) {
  std::istringstream s(text);
  std::vector<double> v;
  std::string w;
  while (s >> w && v.size() <= want) {
    try {
      size_t used = 0;
      const double d = std::stod(w, &used);
      require(used == w.size() && std::isfinite(d), "");
      v.push_back(d);
    } catch (const std::exception&) {
      throw Error("'" + source + "': " + what + " holds '" + w.substr(0, 40) + "', not a finite number");
    }
  }
  require(v.size() == want, "'" + source + "': " + what + " must hold " + std::to_string(want) + " numbers");
  return v;
}

// The value of attribute `name` in the first element `tag` of `xml` (bounded, no entity expansion).
std::optional<std::string> xml_attribute(const std::string& xml, const std::string& tag, const std::string& name) {
  const size_t at = xml.find("<" + tag);
  if (at == std::string::npos) return std::nullopt;
  const size_t end = xml.find('>', at);
  if (end == std::string::npos) return std::nullopt;
  const std::string element = xml.substr(at, end - at);
  const size_t a = element.find(" " + name + "=\"");
  if (a == std::string::npos) return std::nullopt;
  const size_t b = a + name.size() + 3, e = element.find('"', b);
  if (e == std::string::npos) return std::nullopt;
  return element.substr(b, e - b);
}

ExtrinsicRecord decode_urdf(const std::string& text, const std::string& source) {
  ExtrinsicRecord r;
  const auto xyz = xml_attribute(text, "origin", "xyz");
  const auto rpy = xml_attribute(text, "origin", "rpy");
  require(xyz.has_value(), "'" + source + "': the URDF has no <origin xyz=...> in its joint");
  const std::vector<double> t = parse_numbers(*xyz, 3, "origin xyz", source);
  const std::vector<double> a = rpy ? parse_numbers(*rpy, 3, "origin rpy", source) : std::vector<double>{0, 0, 0};
  r.camera_from_lidar = camera::Pose(from_rpy(a[0], a[1], a[2]), {t[0], t[1], t[2]});
  if (auto p = xml_attribute(text, "parent", "link")) r.parent_frame = *p;
  if (auto c = xml_attribute(text, "child", "link")) r.child_frame = *c;
  return r;
}

ExtrinsicRecord decode_tf(const std::string& text, const std::string& source) {
  std::istringstream s(text);
  std::vector<std::string> w;
  std::string x;
  while (s >> x && w.size() < 10) w.push_back(x);
  require(w.size() == 7 || w.size() == 9,
          "'" + source + "': a TF line is 'x y z qx qy qz qw [parent child]' (7 or 9 words), found " + std::to_string(w.size()));
  std::string joined;
  for (size_t i = 0; i < 7; ++i) joined += w[i] + " ";
  const std::vector<double> v = parse_numbers(joined, 7, "the TF line", source);
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  require(std::abs(q.norm() - 1) < 1e-3, "'" + source + "': the quaternion's norm is " + num(q.norm()) + ", not 1");
  ExtrinsicRecord r;
  r.camera_from_lidar = camera::Pose(q.normalized().toRotationMatrix(), {v[0], v[1], v[2]});
  if (w.size() == 9) r.parent_frame = w[7], r.child_frame = w[8];
  return r;
}

ExtrinsicRecord decode_json(const std::string& text, const std::string& source) {
  const nlohmann::json doc = parse_json_text(text, source);
  const JsonField root(doc, source);
  ExtrinsicRecord r;
  std::vector<double> m;
  const JsonField t = root["camera_from_lidar"];
  for (const JsonField& row : t.items(4))
    for (const JsonField& v : row.items(4)) m.push_back(v.number());
  r.camera_from_lidar = pose_from_rows(m, source);
  if (auto s = root.find("camera_from_lidar_sigma")) {
    std::array<double, 6> sig{};
    const std::vector<JsonField> items = s->items(6);
    require(items.size() == 6, "'" + source + "': camera_from_lidar_sigma must hold 6 numbers");
    for (size_t i = 0; i < 6; ++i) sig[i] = items[i].number();
    r.sigma = sig;
  }
  if (auto p = root.find("parent_frame")) r.parent_frame = p->str();
  if (auto c = root.find("child_frame")) r.child_frame = c->str();
  if (auto o = root.find("lidar_range_offset_m")) r.lidar_range_offset_m = o->number();
  return r;
}

// A list of numbers written either as a YAML sequence or as an OpenCV matrix {rows, cols, data}.
std::vector<double> yaml_numbers(const YamlField& f, size_t max_items) {
  if (f.node().IsMap()) {
    const long long rows = f["rows"].integer(1, 16), cols = f["cols"].integer(1, 16);
    std::vector<double> v = f["data"].numbers(max_items);
    if (static_cast<long long>(v.size()) != rows * cols) f.fail("holds " + std::to_string(v.size()) + " numbers, not rows x cols");
    return v;
  }
  return f.numbers(max_items);
}

ExtrinsicRecord decode_yaml(std::string text, const std::string& source) {
  if (text.rfind("%YAML:", 0) == 0) text = text.substr(std::min(text.size(), text.find('\n')));  // OpenCV's directive
  const YAML::Node doc = parse_yaml_text(text, source);
  const YamlField root(doc, source);
  const YamlField t = root["camera_from_lidar"];
  std::vector<double> m;
  if (t.node().IsMap()) {
    require(t["rows"].integer(4, 4) == 4 && t["cols"].integer(4, 4) == 4, "'" + source + "': camera_from_lidar must be 4x4");
    m = t["data"].numbers(16);
  } else {
    for (const YamlField& row : t.items(16)) {
      if (row.node().IsSequence()) {
        for (double v : row.numbers(4)) m.push_back(v);
      } else {
        m.push_back(row.number());
      }
    }
  }
  ExtrinsicRecord r;
  r.camera_from_lidar = pose_from_rows(m, source);
  if (auto s = root.find("camera_from_lidar_sigma")) {
    const std::vector<double> v = yaml_numbers(*s, 6);
    require(v.size() == 6, "'" + source + "': camera_from_lidar_sigma must hold 6 numbers");
    std::array<double, 6> sig{};
    std::copy(v.begin(), v.end(), sig.begin());
    r.sigma = sig;
  }
  if (auto p = root.find("parent_frame")) r.parent_frame = p->str();
  if (auto c = root.find("child_frame")) r.child_frame = c->str();
  if (auto o = root.find("lidar_range_offset_m")) r.lidar_range_offset_m = o->number();
  return r;
}

}  // namespace

ExtrinsicFormat extrinsic_format_from_name(const std::string& name) {
  if (name == "yaml" || name == "opencv") return ExtrinsicFormat::Yaml;
  if (name == "json") return ExtrinsicFormat::Json;
  if (name == "tf") return ExtrinsicFormat::Tf;
  if (name == "urdf") return ExtrinsicFormat::Urdf;
  throw Error("unknown extrinsic format '" + name + "': use yaml, json, tf or urdf");
}

std::string encode_extrinsic(const ExtrinsicRecord& r, ExtrinsicFormat format) {
  validate(r, "the extrinsic to write");
  const camera::Pose& p = r.camera_from_lidar;
  std::ostringstream o;
  o.precision(12);
  const std::vector<double> m = rows_of(p);
  if (format == ExtrinsicFormat::Yaml) {
    o << "%YAML:1.0\n---\n# camera_from_lidar maps LiDAR points into the camera frame (x right, y down, z forward).\n"
      << "parent_frame: " << r.parent_frame << "\nchild_frame: " << r.child_frame << "\n"
      << "camera_from_lidar: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n   data: [ ";
    for (size_t i = 0; i < 16; ++i) o << (i ? ", " : "") << m[i];
    o << " ]\n";
    if (r.sigma) {
      o << "# 1-sigma: rotation vector (rad) x y z, translation (m) x y z\ncamera_from_lidar_sigma: [ ";
      for (size_t i = 0; i < 6; ++i) o << (i ? ", " : "") << (*r.sigma)[i];
      o << " ]\n";
    }
    o << "lidar_range_offset_m: " << r.lidar_range_offset_m << "\n";
  } else if (format == ExtrinsicFormat::Json) {
    nlohmann::json j;
    j["parent_frame"] = r.parent_frame;
    j["child_frame"] = r.child_frame;
    j["camera_from_lidar"] = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) j["camera_from_lidar"].push_back({m[4 * i], m[4 * i + 1], m[4 * i + 2], m[4 * i + 3]});
    if (r.sigma) j["camera_from_lidar_sigma"] = *r.sigma;
    j["lidar_range_offset_m"] = r.lidar_range_offset_m;
    o << j.dump(2) << "\n";
  } else if (format == ExtrinsicFormat::Tf) {
    Eigen::Quaterniond q(p.rotation);
    q.normalize();
    if (q.w() < 0) q.coeffs() *= -1;
    o << p.translation.x() << " " << p.translation.y() << " " << p.translation.z() << " " << q.x() << " " << q.y() << " "
      << q.z() << " " << q.w() << " " << r.parent_frame << " " << r.child_frame << "\n";
  } else {
    const Eigen::Vector3d a = rpy_of(p.rotation);
    o << "<?xml version=\"1.0\"?>\n<!-- camera_from_lidar: the LiDAR's pose in the camera frame, written by Furrow -->\n"
      << "<robot name=\"furrow_camera_lidar\">\n  <link name=\"" << r.parent_frame << "\"/>\n  <link name=\"" << r.child_frame
      << "\"/>\n  <joint name=\"" << r.parent_frame << "_to_" << r.child_frame << "\" type=\"fixed\">\n    <parent link=\""
      << r.parent_frame << "\"/>\n    <child link=\"" << r.child_frame << "\"/>\n    <origin xyz=\"" << p.translation.x()
      << " " << p.translation.y() << " " << p.translation.z() << "\" rpy=\"" << a.x() << " " << a.y() << " " << a.z()
      << "\"/>\n  </joint>\n</robot>\n";
  }
  return o.str();
}

void write_extrinsic(const ExtrinsicRecord& record, ExtrinsicFormat format, const std::filesystem::path& path) {
  write_file_atomic(path, encode_extrinsic(record, format));
}

bool looks_like_extrinsic(const std::string& text) {
  if (text.find("camera_from_lidar") != std::string::npos) return true;
  if (text.find("<robot") != std::string::npos && text.find("<origin") != std::string::npos) return true;
  std::istringstream s(text);
  std::string w;
  int words = 0;
  while (s >> w && words < 12) ++words;
  return (words == 7 || words == 9) && text.find(':') == std::string::npos && text.find('{') == std::string::npos;
}

ExtrinsicRecord decode_extrinsic(const std::string& text, const std::string& source) {
  require(text.size() <= (1u << 20), "'" + source + "': larger than 1 MiB: not an extrinsic file");
  ExtrinsicRecord r;
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw Error("'" + source + "' is empty");
  if (text[first] == '{') r = decode_json(text, source);
  else if (text[first] == '<') r = decode_urdf(text, source);
  else if (text.find("camera_from_lidar") != std::string::npos) r = decode_yaml(text, source);
  else r = decode_tf(text, source);
  validate(r, source);
  return r;
}

// Bounded read: an extrinsic is a few hundred bytes; a huge file is refused before it is read whole.
ExtrinsicRecord read_extrinsic(const std::filesystem::path& path) {
  return decode_extrinsic(read_file(path, std::uint64_t(1) << 20), path.string());
}

}  // namespace furrow::io
