// Preset YAML writer and reader.
#include "core/seg/preset_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace furrow::seg {

void save_preset(const std::filesystem::path& path, const SegmentOptions& options) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  const Factor& f = options.factor;
  fs << "furrow_preset" << 1;
  fs << "factor" << factor_to_string(f);
  fs << "kind" << (f.kind == FactorKind::Linear ? "linear" : "green_dominant");
  fs << "weights_rgb" << std::vector<double>{f.r, f.g, f.b};
  fs << "offset" << f.offset;
  fs << "range" << to_string(options.range);
  fs << "threshold" << to_string(options.threshold);
  fs << "morphology" << to_string(options.morphology);
  fs << "morph_kernel_px" << options.morph_kernel_px;
  io::write_file_atomic(path, fs.releaseAndGetString());
}

namespace {

// Typed preset keys: a wrong type or value names the preset and the key instead of reading as 0.
class PresetReader {
 public:
  PresetReader(const cv::FileStorage& fs, std::string where) : fs_(fs), where_(std::move(where)) {}
  bool has(const char* key) const { return !fs_[key].empty(); }
  [[noreturn]] void fail(const char* key, const std::string& message) const { throw Error(where_ + ": " + key + " " + message); }

  std::string text(const char* key) const {
    const cv::FileNode n = fs_[key];
    if (!n.isString()) fail(key, "must be a string");
    return static_cast<std::string>(n);
  }
  double number(const char* key) const {
    const cv::FileNode n = fs_[key];
    if (!n.isInt() && !n.isReal()) fail(key, "must be a number");
    const double v = static_cast<double>(n);
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  }
  int integer(const char* key, int lo, int hi) const {
    const cv::FileNode n = fs_[key];
    if (!n.isInt()) fail(key, "must be an integer");
    const int v = static_cast<int>(n);
    if (v < lo || v > hi) fail(key, "is " + std::to_string(v) + ", outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
  }
  std::vector<double> numbers(const char* key, size_t count) const {
    const cv::FileNode n = fs_[key];
    if (n.empty()) fail(key, "is missing");
    if (!n.isSeq() || n.size() != count) fail(key, "must be a list of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (const cv::FileNode& item : n) {
      if (!item.isInt() && !item.isReal()) fail(key, "must be a list of " + std::to_string(count) + " numbers");
      out.push_back(static_cast<double>(item));
      if (!std::isfinite(out.back())) fail(key, "must hold finite numbers");
    }
    return out;
  }
  // A value parsed by one of segment.h's from-string functions; their message gains the key.
  template <typename Parse>
  auto parsed(const char* key, Parse parse) const {
    const std::string t = text(key);
    try {
      return parse(t);
    } catch (const Error& e) {
      fail(key, std::string("is wrong: ") + e.what());
    }
  }

 private:
  const cv::FileStorage& fs_;
  std::string where_;
};

SegmentOptions preset_from(const cv::FileStorage& fs, const std::string& where) {
  require(fs.isOpened(), "cannot open " + where);
  const PresetReader rd(fs, where);
  require(rd.has("furrow_preset"), where + " has no furrow_preset key: not a segmentation preset");
  SegmentOptions o;
  const std::string kind = rd.has("kind") ? rd.text("kind") : "linear";
  if (kind == "green_dominant") {
    o.factor = parse_factor("G>R and G>B");
  } else {
    if (kind != "linear") rd.fail("kind", "must be linear or green_dominant, got " + kind);
    const std::vector<double> w = rd.numbers("weights_rgb", 3);
    if (w[0] == 0 && w[1] == 0 && w[2] == 0) rd.fail("weights_rgb", "are all zero");
    o.factor.kind = FactorKind::Linear;
    o.factor.r = w[0];
    o.factor.g = w[1];
    o.factor.b = w[2];
    o.factor.offset = rd.has("offset") ? rd.number("offset") : 0.0;
    o.factor.name = rd.has("factor") ? rd.text("factor") : factor_to_string(o.factor);
  }
  if (rd.has("range")) o.range = rd.parsed("range", range_mode_from_string);
  if (rd.has("threshold")) o.threshold = rd.parsed("threshold", parse_threshold);
  if (rd.has("morphology")) o.morphology = rd.parsed("morphology", morphology_from_string);
  if (rd.has("morph_kernel_px")) o.morph_kernel_px = rd.integer("morph_kernel_px", 1, 255);
  return o;
}

}  // namespace

SegmentOptions decode_preset(const std::string& text, const std::string& source) {
  const std::string where = "preset " + source;
  // OpenCV's in-memory parser reads past the end on embedded NUL bytes; a YAML preset has none.
  require(text.find('\0') == std::string::npos, where + " holds NUL bytes: not a YAML preset");
  // A preset nests one flow list (weights_rgb: [r, g, b]). Deeper bracket nesting is refused before
  // OpenCV sees it: its YAML parser spins for minutes on some nested flow input (found by fuzzing).
  int depth = 0, deepest = 0;
  for (char c : text) {
    if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    else if ((c == ']' || c == '}') && depth > 0) --depth;
  }
  require(deepest <= 2, where + " nests brackets " + std::to_string(deepest) + " deep: not a segmentation preset");
  // One document: OpenCV's parser also spins on a second %YAML directive (found by fuzzing).
  const size_t directive = text.find("%YAML");
  require(directive == std::string::npos || (directive == 0 && text.find("%YAML", 1) == std::string::npos),
          where + " holds more than one YAML document: not a segmentation preset");
  size_t markers = text.rfind("---", 0) == 0 ? 1 : 0;
  for (size_t at = text.find("\n---"); at != std::string::npos; at = text.find("\n---", at + 1)) ++markers;
  require(markers <= 1, where + " holds more than one YAML document marker (---): not a segmentation preset");
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    return preset_from(fs, where);
  } catch (const cv::Exception& e) {
    throw Error(where + " is not OpenCV YAML: " + e.err);
  }
}

SegmentOptions load_preset(const std::filesystem::path& path) {
  // Presets are a few hundred bytes; 1 MiB leaves room for comments and refuses anything else.
  return decode_preset(io::read_file(path, std::uint64_t(1) << 20), path.string());
}

}  // namespace furrow::seg
