// Preset YAML writer and reader.
#include "core/seg/preset_io.h"

#include <cmath>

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

SegmentOptions load_preset(const std::filesystem::path& path) {
  const std::string where = "preset " + path.string();
  cv::FileStorage fs;
  try {
    fs.open(path.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw Error(where + " is not OpenCV YAML: " + e.err);
  }
  require(fs.isOpened(), "cannot open " + where);
  require(!fs["furrow_preset"].empty(), where + " has no furrow_preset key: not a segmentation preset");
  SegmentOptions o;
  const std::string kind = fs["kind"].empty() ? "linear" : static_cast<std::string>(fs["kind"]);
  if (kind == "green_dominant") {
    o.factor = parse_factor("G>R and G>B");
  } else {
    require(kind == "linear", where + ": kind must be linear or green_dominant, got " + kind);
    std::vector<double> w;
    fs["weights_rgb"] >> w;
    require(w.size() == 3, where + ": weights_rgb must hold three numbers [r, g, b]");
    require(w[0] != 0 || w[1] != 0 || w[2] != 0, where + ": weights_rgb are all zero");
    o.factor.kind = FactorKind::Linear;
    o.factor.r = w[0];
    o.factor.g = w[1];
    o.factor.b = w[2];
    o.factor.offset = fs["offset"].empty() ? 0.0 : static_cast<double>(fs["offset"]);
    require(std::isfinite(w[0]) && std::isfinite(w[1]) && std::isfinite(w[2]) && std::isfinite(o.factor.offset),
            where + ": weights_rgb and offset must be finite numbers");
    o.factor.name = fs["factor"].empty() ? factor_to_string(o.factor) : static_cast<std::string>(fs["factor"]);
  }
  if (!fs["range"].empty()) o.range = range_mode_from_string(fs["range"]);
  if (!fs["threshold"].empty()) o.threshold = parse_threshold(fs["threshold"]);
  if (!fs["morphology"].empty()) o.morphology = morphology_from_string(fs["morphology"]);
  if (!fs["morph_kernel_px"].empty()) o.morph_kernel_px = static_cast<int>(fs["morph_kernel_px"]);
  return o;
}

}  // namespace furrow::seg
