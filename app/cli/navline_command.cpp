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

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "app/cli/command.h"
#include "app/cli/seg_cli_common.h"
#include "core/io/atomic_file.h"
#include "core/seg/navline.h"
#include "core/util/error.h"
#include "core/util/timing.h"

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
};

// Frames from a folder of images (sorted by name) or from a video file.
class FrameSource {
 public:
  explicit FrameSource(const std::string& input) {
    require(fs::exists(input), "input not found: " + input + " (give a folder of images or a video file)");
    if (fs::is_directory(input)) {
      files_ = list_images(input);
    } else {
      video_.open(input);
      require(video_.isOpened(), "cannot open video " + input + " (OpenCV VideoCapture failed: unknown format?)");
    }
  }
  bool next(cv::Mat& frame, std::string& name) {
    if (!files_.empty() || index_ > 0 || !video_.isOpened()) {
      if (index_ >= files_.size()) return false;
      frame = cv::imread(files_[index_].string(), cv::IMREAD_COLOR);
      require(!frame.empty(), "cannot read image " + files_[index_].string());
      name = files_[index_].stem().string();
      ++index_;
      return true;
    }
    if (!video_.read(frame) || frame.empty()) return false;
    name = std::to_string(frame_number_++);
    return true;
  }

 private:
  std::vector<fs::path> files_;
  size_t index_ = 0;
  cv::VideoCapture video_;
  int frame_number_ = 0;
};

struct Stats {
  int frames = 0, found = 0;
  double sum_lat = 0, sum_lat2 = 0, sum_head = 0, sum_head2 = 0, sum_ms = 0;
  int metric = 0;
};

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
  cmd->add_option("--csv", a->csv, "Output CSV: frame,method,lateral_m,heading_deg,ms")->required();
  cmd->callback([&context, a] {
    const seg::SegmentOptions seg_options = make_segment_options(a->seg);
    std::vector<seg::NavMethod> methods;
    for (const std::string& m : a->methods) methods.push_back(seg::nav_method_from_string(m));
    require(!methods.empty(), "give at least one --method");
    std::optional<seg::GroundCamera> camera;
    if (!a->calib.empty()) camera = seg::read_ground_camera(a->calib, a->camera_height_m, a->tilt_deg);
    FrameSource source(a->input);
    std::ostringstream csv;
    csv << "frame,method,lateral_m,heading_deg,ms\n";
    std::vector<Stats> stats(methods.size());
    cv::Mat frame;
    std::string name;
    int frames = 0;
    while (source.next(frame, name)) {
      ++frames;
      Stopwatch seg_watch;
      const seg::SegmentResult s = seg::segment_fast(frame, seg_options);
      const double seg_ms = seg_watch.elapsed_ms();
      for (size_t k = 0; k < methods.size(); ++k) {
        seg::NavOptions nav;
        nav.method = methods[k];
        nav.work_width_px = a->work_width_px;
        Stopwatch watch;
        const seg::NavLineResult line = seg::fit_navigation_line(s.mask, nav);
        std::optional<seg::GroundLine> ground;
        if (line.found && camera) ground = seg::line_to_ground(line.line, *camera, frame.rows);
        const double ms = seg_ms + watch.elapsed_ms();
        Stats& st = stats[k];
        ++st.frames;
        st.sum_ms += ms;
        if (line.found) ++st.found;
        csv << name << "," << seg::to_string(methods[k]) << ",";
        if (ground && ground->valid) {
          csv << std::fixed << std::setprecision(5) << ground->lateral_m << "," << ground->heading_deg;
          ++st.metric;
          st.sum_lat += ground->lateral_m;
          st.sum_lat2 += ground->lateral_m * ground->lateral_m;
          st.sum_head += ground->heading_deg;
          st.sum_head2 += ground->heading_deg * ground->heading_deg;
        } else {
          csv << ",";
        }
        csv << "," << std::fixed << std::setprecision(3) << ms << "\n";
        if (!line.found) std::cerr << "frame " << name << " (" << seg::to_string(methods[k]) << "): " << line.reason << "\n";
        else if (ground && !ground->valid) std::cerr << "frame " << name << ": " << ground->reason << "\n";
      }
    }
    require(frames > 0, "no frames read from " + a->input);
    io::write_file_atomic(a->csv, csv.str());
    std::cout << "method     frames  found  lateral_mean_m  lateral_std_m  heading_mean_deg  heading_std_deg  ms_per_frame\n";
    for (size_t k = 0; k < methods.size(); ++k) {
      const Stats& st = stats[k];
      std::cout << std::left << std::setw(10) << seg::to_string(methods[k]) << std::right << std::setw(7) << st.frames
                << std::setw(7) << st.found;
      if (st.metric > 0) {
        const double n = st.metric;
        const double ml = st.sum_lat / n, mh = st.sum_head / n;
        std::cout << std::fixed << std::setprecision(4) << std::setw(16) << ml << std::setw(15)
                  << std::sqrt(std::max(0.0, st.sum_lat2 / n - ml * ml)) << std::setprecision(3) << std::setw(18) << mh
                  << std::setw(17) << std::sqrt(std::max(0.0, st.sum_head2 / n - mh * mh));
      } else {
        std::cout << std::setw(16) << "-" << std::setw(15) << "-" << std::setw(18) << "-" << std::setw(17) << "-";
      }
      std::cout << std::fixed << std::setprecision(3) << std::setw(14) << st.sum_ms / std::max(1, st.frames) << "\n";
    }
    std::cout << "wrote " << a->csv << "\n";
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
