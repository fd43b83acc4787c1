// Preset YAML writer and reader.
#include "core/seg/preset_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/io/atomic_file.h"
#include "core/io/yaml_fields.h"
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
  fs << "flatten_light_sigma_px" << options.flatten_light_sigma_px;
  fs << "smooth_sigma_px" << options.smooth_sigma_px;
  io::write_file_atomic(path, fs.releaseAndGetString());
}

namespace {

// A value parsed by one of segment.h's from-string functions; its message gains the key.
template <typename Parse>
auto parsed(const io::YamlField& field, Parse parse) {
  const std::string t = field.str();
  try {
    return parse(t);
  } catch (const Error& e) {
    field.fail(std::string("is wrong: ") + e.what());
  }
}

SegmentOptions preset_from(const io::YamlField& root, const std::string& where) {
  if (!root.node().IsMap()) throw Error(where + " is not a map of keys: not a segmentation preset");
  require(root.find("furrow_preset").has_value(), where + " has no furrow_preset key: not a segmentation preset");
  SegmentOptions o;
  const std::string kind = root.find("kind") ? root["kind"].str() : "linear";
  if (kind == "green_dominant") {
    o.factor = parse_factor("G>R and G>B");
  } else {
    if (kind != "linear") root["kind"].fail("must be linear or green_dominant, got " + kind.substr(0, 40));
    const io::YamlField weights = root["weights_rgb"];
    const std::vector<double> w = weights.numbers(3);
    if (w.size() != 3) weights.fail("must be a list of 3 numbers");
    if (w[0] == 0 && w[1] == 0 && w[2] == 0) weights.fail("are all zero");
    o.factor.kind = FactorKind::Linear;
    o.factor.r = w[0];
    o.factor.g = w[1];
    o.factor.b = w[2];
    o.factor.offset = root.find("offset") ? root["offset"].number() : 0.0;
    o.factor.name = root.find("factor") ? root["factor"].str() : factor_to_string(o.factor);
  }
  if (auto f = root.find("range")) o.range = parsed(*f, range_mode_from_string);
  if (auto f = root.find("threshold")) o.threshold = parsed(*f, parse_threshold);
  if (auto f = root.find("morphology")) o.morphology = parsed(*f, morphology_from_string);
  if (auto f = root.find("morph_kernel_px")) o.morph_kernel_px = static_cast<int>(f->integer(1, 255));
  if (auto f = root.find("flatten_light_sigma_px")) {
    const double sigma = f->number();
    if (!std::isfinite(sigma) || sigma < 0 || sigma > 1000) f->fail("must be 0 (off) or a blur sigma in (0, 1000] pixels");
    o.flatten_light_sigma_px = sigma;
  }
  if (auto f = root.find("smooth_sigma_px")) {
    const double sigma = f->number();
    if (!smooth_sigma_off_or_valid(sigma))
      f->fail("must be 0 (off) or a blur sigma in (0, " + std::to_string(static_cast<int>(kMaxSmoothSigmaPx)) + "] pixels");
    o.smooth_sigma_px = sigma;
  }
  return o;
}

}  // namespace

// Read with yaml-cpp, not cv::FileStorage: OpenCV 4.6's YAML parser spins for minutes on some short
// hostile inputs (four found by fuzzing), and a preset holds no OpenCV matrices. The writer stays
// cv::FileStorage so the robot reads presets with plain OpenCV.
SegmentOptions decode_preset(const std::string& text, const std::string& source) {
  const std::string where = "preset " + source;
  require(text.find('\0') == std::string::npos, where + " holds NUL bytes: not a YAML preset");
  // A preset nests one flow list (weights_rgb: [r, g, b]); deep nesting would only exercise the
  // parser's recursion, so it is refused before parsing.
  int depth = 0, deepest = 0;
  for (char c : text) {
    if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    else if ((c == ']' || c == '}') && depth > 0) --depth;
  }
  require(deepest <= 2, where + " nests brackets " + std::to_string(deepest) + " deep: not a segmentation preset");
  // OpenCV writes "%YAML:1.0", which is not a YAML 1.2 directive; the line is dropped before parsing.
  std::string body = text;
  if (body.rfind("%YAML:", 0) == 0) body = body.substr(std::min(body.size(), body.find('\n')));
  const YAML::Node doc = io::parse_yaml_text(body, source);
  return preset_from(io::YamlField(doc, source), where);
}

SegmentOptions load_preset(const std::filesystem::path& path) {
  // Presets are a few hundred bytes; 1 MiB leaves room for comments and refuses anything else.
  return decode_preset(io::read_file(path, std::uint64_t(1) << 20), path.string());
}

}  // namespace furrow::seg
