// `furrow calibrate mono|stereo`: detects the board in every image, calibrates, prints a short
// summary (per-view table, RMS, intrinsics with 1-sigma, worst view, warnings) and writes the
// OpenCV file named by --out (.yaml/.yml/.xml/.json).
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/cli/command.h"
#include "core/board/detect.h"
#include "core/dataset/formats.h"
#include "core/dataset/image_sets.h"
#include "core/calib/mono.h"
#include "core/calib/stereo.h"
#include "core/io/calibration_file.h"
#include "core/util/error.h"

namespace furrow::app {
namespace {

struct CalibrateArgs {
  std::string board = "9x6";
  double square_m = 0.025;
  std::string model = "pinhole";
  std::string out;
  std::vector<std::string> images, left, right;
};

std::string base(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string with_sigma(double v, double sigma, int digits) {
  return fixed(v, digits) + (std::isfinite(sigma) ? " +- " + fixed(sigma, digits) : std::string(" +- ?"));
}

camera::Model parse_model(const std::string& name) {
  if (name == "pinhole") return camera::Model::Pinhole;
  if (name == "fisheye") return camera::Model::Fisheye;
  throw Error("unknown camera model '" + name + "': use pinhole or fisheye");
}

void require_found(const board::DetectionSet& set, const board::Chessboard& b, const std::string& what) {
  if (set.found_count >= 3) return;
  std::string first_reason;
  for (const board::ImageDetection& d : set.images)
    if (!d.found()) {
      first_reason = base(d.source) + ": " + d.reason;
      break;
    }
  throw Error("chessboard " + b.size_text() + " found in only " + std::to_string(set.found_count) + " of " +
              std::to_string(set.images.size()) + (what.empty() ? "" : " " + what) + " images, need at least 3 (" + first_reason + ")");
}

void print_intrinsics(std::ostream& out, const std::string& label, const camera::Intrinsics& in, const camera::Intrinsics& s) {
  out << label << "fx " << with_sigma(in.fx, s.fx, 2) << " px, fy " << with_sigma(in.fy, s.fy, 2) << " px, cx "
      << with_sigma(in.cx, s.cx, 2) << " px, cy " << with_sigma(in.cy, s.cy, 2) << " px\n";
  const bool fisheye = in.model == camera::Model::Fisheye;
  const char* names[] = {"k1", "k2", fisheye ? "k3" : "p1", fisheye ? "k4" : "p2", "k3"};
  out << label << (fisheye ? "fisheye " : "pinhole ");
  for (int i = 0; i < (fisheye ? 4 : 5); ++i)
    out << names[i] << " " << with_sigma(in.dist[static_cast<size_t>(i)], s.dist[static_cast<size_t>(i)], 5) << (i < (fisheye ? 3 : 4) ? ", " : "\n");
}

// Image arguments as files: a folder stands for all its images, sorted by name (core/dataset).
std::vector<std::string> expand_images(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    std::error_code ec;
    if (std::filesystem::is_directory(a, ec))
      for (const std::filesystem::path& p : dataset::list_images(a)) out.push_back(p.string());
    else
      out.push_back(a);
  }
  return out;
}

void write_out(const io::CalibrationRecord& record, const std::string& out) {
  const io::WriteReport w = io::write_calibration(record, io::Format::OpenCv, out);
  for (const std::string& n : w.notes) std::cout << "note: " << n << "\n";
  std::cout << "wrote " << out << "\n";
}

void run_mono(const CalibrateArgs& a) {
  const board::Chessboard b = board::parse_chessboard(a.board, a.square_m);
  calib::MonoOptions options;
  options.model = parse_model(a.model);
  require(!a.out.empty(), "--out FILE is required");
  const std::vector<std::string> images = expand_images(a.images);
  const board::DetectionSet set = board::detect_chessboard_files(images, b);
  require_found(set, b, "");
  const std::vector<calib::View> views = calib::views_from_detections(set);
  const calib::MonoResult r = calib::calibrate_mono(b, set.image_size, views, options);

  std::cout << std::left << std::setw(24) << "image" << std::setw(16) << "status" << std::right << std::setw(10) << "rms px"
            << "  note\n";
  size_t v = 0;
  for (const board::ImageDetection& d : set.images) {
    std::cout << std::left << std::setw(24) << base(d.source) << std::setw(16) << board::to_string(d.status);
    if (d.found()) {
      const calib::ViewResult& vr = r.views[v];
      std::cout << std::right << std::setw(10) << fixed(vr.pixel_rms, 3) << "  "
                << (static_cast<int>(v) == r.worst_view ? "worst " : "") << (vr.used ? "" : vr.exclusion);
      ++v;
    } else {
      std::cout << std::right << std::setw(10) << "-" << "  " << d.reason;
    }
    std::cout << "\n";
  }
  std::cout << set.found_count << " of " << set.images.size() << " boards found (" << fixed(set.total_ms / 1000, 2) << " s); "
            << r.views_used << " views used, " << r.corners_used << " corners\n";
  std::cout << "RMS " << fixed(r.pixel_rms, 4) << " px (" << a.model << ", solved in " << fixed(r.total_ms, 0) << " ms)\n";
  print_intrinsics(std::cout, "", r.intrinsics, r.intrinsics_sigma);
  if (r.worst_view >= 0)
    std::cout << "worst view: " << base(r.views[static_cast<size_t>(r.worst_view)].name) << " ("
              << fixed(r.views[static_cast<size_t>(r.worst_view)].pixel_rms, 3) << " px)\n";
  std::cout << "outlier threshold " << fixed(r.rejection_threshold_px, 2) << " px, rejected " << r.rejected_views.size() << "\n";
  for (const std::string& w : r.warnings) std::cout << "warning: " << w << "\n";
  for (size_t i = 0; i < r.coverage.suggestions.size() && i < 3; ++i) std::cout << "next: " << r.coverage.suggestions[i] << "\n";
  write_out(io::make_record(r, b), a.out);
}

void run_stereo(const CalibrateArgs& args) {
  CalibrateArgs a = args;
  a.left = expand_images(args.left);
  a.right = expand_images(args.right);
  const board::Chessboard b = board::parse_chessboard(a.board, a.square_m);
  require(!a.out.empty(), "--out FILE is required");
  require(!a.left.empty() && !a.right.empty(), "give the images of both cameras: --left IMAGES... --right IMAGES...");
  const dataset::StereoPairs pairs_in(std::vector<std::filesystem::path>(a.left.begin(), a.left.end()),
                                      std::vector<std::filesystem::path>(a.right.begin(), a.right.end()), "--left/--right");
  calib::StereoOptions options;
  options.mono.model = parse_model(a.model);
  const board::DetectionSet L = board::detect_chessboard_files(a.left, b), R = board::detect_chessboard_files(a.right, b);
  require_found(L, b, "left");
  require_found(R, b, "right");
  std::vector<calib::StereoView> pairs;
  std::vector<std::string> skipped;
  for (size_t i = 0; i < a.left.size(); ++i) {
    if (L.images[i].found() && R.images[i].found())
      pairs.push_back({a.left[i], a.right[i], L.images[i].corners, R.images[i].corners});
    else
      skipped.push_back(base(a.left[i]) + " / " + base(a.right[i]) + ": " +
                        (!L.images[i].found() ? "left " + L.images[i].reason : "right " + R.images[i].reason));
  }
  require(pairs.size() >= 3, "the board is in both images of only " + std::to_string(pairs.size()) + " pairs, need at least 3");
  const calib::StereoResult r = calib::calibrate_stereo(b, L.image_size, R.image_size, pairs, options);

  std::cout << std::left << std::setw(36) << "pair" << std::right << std::setw(9) << "left px" << std::setw(10) << "right px"
            << "  note\n";
  for (const calib::StereoPairResult& p : r.pairs)
    std::cout << std::left << std::setw(36) << (base(p.left_name) + " / " + base(p.right_name)) << std::right << std::setw(9)
              << fixed(p.left_rms, 3) << std::setw(10) << fixed(p.right_rms, 3) << "  " << p.exclusion << "\n";
  for (const std::string& s : skipped) std::cout << std::left << std::setw(36) << s << "\n";
  std::cout << r.pairs_used << " of " << a.left.size() << " pairs used; RMS " << fixed(r.pixel_rms, 4) << " px; rectified vertical error "
            << fixed(r.rectification.vertical_error_px, 3) << " px\n";
  std::cout << "baseline " << with_sigma(r.baseline_m * 1000, r.baseline_sigma_m * 1000, 3) << " mm, rotation "
            << fixed(r.rotation_deg, 3) << " deg, T = [" << fixed(r.T[0], 5) << ", " << fixed(r.T[1], 5) << ", " << fixed(r.T[2], 5)
            << "] m (right_from_left)\n";
  print_intrinsics(std::cout, "left:  ", r.left_intrinsics, r.left_sigma);
  print_intrinsics(std::cout, "right: ", r.right_intrinsics, r.right_sigma);
  for (const std::string& w : r.warnings) std::cout << "warning: " << w << "\n";
  write_out(io::make_record(r, b), a.out);
}

}  // namespace

void add_calibrate_command(CLI::App& root, CommandContext& context) {
  CLI::App& group = subcommand_group(root, "calibrate", "Calibrate a camera or a stereo pair from chessboard images");
  auto args = std::make_shared<CalibrateArgs>();
  auto common = [args](CLI::App* cmd) {
    cmd->add_option("--board", args->board, "Inner corners COLSxROWS, e.g. 9x6")->required();
    cmd->add_option("--square", args->square_m, "Square size in metres, e.g. 0.025")->required();
    cmd->add_option("--model", args->model, "Camera model: pinhole (k1 k2 p1 p2 k3) or fisheye")->check(CLI::IsMember({"pinhole", "fisheye"}));
    cmd->add_option("--out", args->out, "Output file: OpenCV .yaml/.yml/.xml/.json")->required();
  };
  CLI::App* mono = group.add_subcommand("mono", "Calibrate one camera");
  common(mono);
  mono->add_option("images", args->images, "Chessboard images, or folders of them")->required();
  mono->callback([&context, args] {
    run_mono(*args);
    context.exit_code = 0;
  });
  CLI::App* stereo = group.add_subcommand("stereo", "Calibrate a stereo pair (right_from_left, rectification)");
  common(stereo);
  stereo->add_option("--left", args->left, "Left camera images")->required();
  stereo->add_option("--right", args->right, "Right camera images, same order")->required();
  stereo->callback([&context, args] {
    run_stereo(*args);
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
