// `furrow navline --input DIR|VIDEO --factor SPEC --method triangle|lsq|hough [--calib FILE]
// [--camera-height M] [--tilt-deg D] --csv FILE`: navigation line per frame, with lateral
// deviation and heading error on the floor when a camera model is given; CSV columns
// frame,method,lateral_m,heading_deg,ms.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "app/cli/command.h"
#include "app/cli/seg_cli_common.h"
#include "core/dataset/image_sets.h"
#include "core/dataset/streams.h"
#include "core/io/atomic_file.h"
#include "core/seg/navline.h"
#include "core/seg/sequence.h"
#include "core/util/error.h"
#include "core/util/progress.h"

namespace furrow::app {
namespace {

namespace fs = std::filesystem;

struct NavArgs {
  SegArgs seg;
  std::string input, calib, csv;
  std::vector<std::string> methods{"triangle"};
  double camera_height_m = 0.45;
  double tilt_deg = 8.0;
  int work_width_px = 640;
  int max_width_px = 0;  // 0: segment the full frame
};

// A folder of images (sorted by name) or a video file.
std::unique_ptr<dataset::Capture> open_input(const std::string& input) {
  std::error_code ec;
  require(fs::exists(input, ec), "input not found: " + input + " (give a folder of images or a video file)");
  if (fs::is_directory(input, ec)) return std::make_unique<dataset::ImageSet>(dataset::ImageSet::from_folder(input));
  return std::make_unique<dataset::VideoFile>(input);
}

}  // namespace

void add_navline_command(CLI::App& root, CommandContext& context) {
  auto* cmd = root.add_subcommand("navline", "Navigation line per frame (triangle, least squares, Hough) and its floor deviation");
  auto a = std::make_shared<NavArgs>();
  add_seg_options(*cmd, a->seg);
  cmd->add_option("--input", a->input, "Folder of images or a video file")->required();
  cmd->add_option("--method", a->methods, "triangle | lsq | hough (comma list for several)")->delimiter(',');
  cmd->add_option("--calib", a->calib, "OpenCV YAML with camera_matrix (calibration export or synth truth.yaml)");
  cmd->add_option("--camera-height", a->camera_height_m, "Camera height above the floor, m")->check(CLI::PositiveNumber);
  cmd->add_option("--tilt-deg", a->tilt_deg, "Camera tilt below the horizontal, degrees")->check(CLI::Range(-89.0, 89.0));
  cmd->add_option("--work-width", a->work_width_px, "Width the mask is reduced to for the line fit, pixels (0: full)");
  cmd->add_option("--max-width", a->max_width_px, "Frames wider than this are reduced first, pixels (0: never; the panel uses 1920)");
  cmd->add_option("--csv", a->csv, "Output CSV: frame,method,lateral_m,heading_deg,ms")->required();
  cmd->callback([&context, a] {
    const seg::SegmentOptions seg_options = make_segment_options(a->seg);
    std::vector<seg::NavMethod> methods;
    for (const std::string& m : a->methods) methods.push_back(seg::nav_method_from_string(m));
    require(!methods.empty(), "give at least one --method");
    // The same sequence analysis as the Segmentation panel's Stability tab (core/seg/sequence.h).
    seg::SequenceOptions options;
    options.segment = seg_options;
    options.methods = methods;
    options.nav.work_width_px = a->work_width_px;
    options.camera_height_m = a->camera_height_m;
    options.tilt_deg = a->tilt_deg;
    options.max_width_px = a->max_width_px;
    options.assume_camera = false;  // floor numbers only with --calib
    const std::unique_ptr<dataset::Capture> source = open_input(a->input);
    const seg::SequenceResult r = seg::analyse_sequence(*source, a->calib, options, 0, Progress{});
    const bool video = source->kind() == dataset::CaptureKind::Video;
    std::ostringstream csv;
    csv << "frame,method,lateral_m,heading_deg,ms\n";
    for (size_t i = 0; i < r.name.size(); ++i) {
      const std::string name = video ? std::to_string(static_cast<long long>(r.frame[i])) : r.name[i];
      for (const seg::SequenceSeries& s : r.series) {
        csv << name << "," << seg::to_string(s.method) << ",";
        if (std::isfinite(s.lateral_m[i]))
          csv << std::fixed << std::setprecision(5) << s.lateral_m[i] << "," << s.heading_deg[i];
        else
          csv << ",";
        csv << "," << std::fixed << std::setprecision(3) << s.ms[i] << "\n";
        if (!s.found[i]) std::cerr << "frame " << name << " (" << seg::to_string(s.method) << "): " << s.reason[i] << "\n";
        else if (!a->calib.empty() && !s.reason[i].empty()) std::cerr << "frame " << name << ": " << s.reason[i] << "\n";
      }
    }
    io::write_file_atomic(a->csv, csv.str());
    std::cout << "method     frames  found  lateral_mean_m  lateral_std_m  heading_mean_deg  heading_std_deg  ms_per_frame\n";
    for (const seg::SequenceSeries& s : r.series) {
      const seg::StabilityStats st = seg::stability_stats(s);
      std::cout << std::left << std::setw(10) << seg::to_string(s.method) << std::right << std::setw(7) << st.frames
                << std::setw(7) << st.found;
      if (st.on_floor > 0) {
        std::cout << std::fixed << std::setprecision(4) << std::setw(16) << st.lateral_mean_m << std::setw(15)
                  << st.lateral_std_m << std::setprecision(3) << std::setw(18) << st.heading_mean_deg << std::setw(17)
                  << st.heading_std_deg;
      } else {
        std::cout << std::setw(16) << "-" << std::setw(15) << "-" << std::setw(18) << "-" << std::setw(17) << "-";
      }
      std::cout << std::fixed << std::setprecision(3) << std::setw(14) << st.ms_per_frame << "\n";
    }
    std::cout << "wrote " << a->csv << "\n";
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
