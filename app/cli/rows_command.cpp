// `furrow rows --input DIR|VIDEO --factor SPEC [--threshold T] [--calib FILE] [--camera-height M]
// [--tilt-deg D] --csv`: crop rows per frame (core/seg/rows.h) and the navigation line between
// the rows either side of the camera. CSV: frame,row,u_top,v_top,u_bottom,v_bottom,lateral_m,
// heading_deg with a line per detected row (row 0 the leftmost) and one `nav` line per frame.
#include <cmath>
#include <cstdint>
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
#include "core/seg/rows.h"
#include "core/seg/sequence.h"
#include "core/util/error.h"

namespace furrow::app {
namespace {

namespace fs = std::filesystem;

struct RowsArgs {
  SegArgs seg;
  std::string input, calib, csv_file;
  bool csv = false, curved = false, straddle = false, stems = false, no_stems = false, no_fill_rows = false;
  // Unset: the --calib file's camera_height_m and tilt_deg (a synth truth.yaml has them), else 1 m, 25 degrees.
  std::optional<double> camera_height_m, tilt_deg;
  double fov_deg = 78.0;
  double spacing_m = 0;
  // The floor the rows are fitted over; unset: RowOptions' straight or curved floor.
  std::optional<double> half_width_m, depth_m, max_range_m, max_footprint_m;
};

// A folder of images (sorted by name) or a video file, read through core/dataset.
std::unique_ptr<dataset::Capture> open_input(const std::string& input) {
  std::error_code ec;
  require(fs::exists(input, ec), "input not found: " + input + " (give a folder of images or a video file)");
  if (fs::is_directory(input, ec)) return std::make_unique<dataset::ImageSet>(dataset::ImageSet::from_folder(input));
  return std::make_unique<dataset::VideoFile>(input);
}

void csv_ends(std::ostream& os, const seg::CropRow& row) {
  os << std::fixed << std::setprecision(2) << row.top_px.x << "," << row.top_px.y << "," << row.bottom_px.x << ","
     << row.bottom_px.y;
}

}  // namespace

void add_rows_command(CLI::App& root, CommandContext& context) {
  auto* cmd = root.add_subcommand("rows", "Crop rows per frame and the navigation line between them, with its floor deviation");
  auto a = std::make_shared<RowsArgs>();
  add_seg_options(*cmd, a->seg);
  cmd->add_option("--input", a->input, "Folder of images or a video file")->required();
  cmd->add_option("--calib", a->calib, "OpenCV YAML with camera_matrix (calibration export or synth truth.yaml)");
  cmd->add_option("--camera-height", a->camera_height_m, "Camera height above the floor, m (default: the --calib file's camera_height_m when it has one, else 1.0)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--tilt-deg", a->tilt_deg, "Camera tilt below the horizontal, degrees (default: the --calib file's tilt_deg when it has one, else 25)")
      ->check(CLI::Range(-89.0, 89.0));
  cmd->add_option("--fov-deg", a->fov_deg, "Diagonal field of view without --calib, degrees (default 78)")
      ->check(CLI::Range(1.0, 179.0));
  cmd->add_option("--spacing-m", a->spacing_m, "Row spacing, m (default: estimated per frame)")->check(CLI::NonNegativeNumber);
  const seg::RowOptions defaults;
  const seg::RowFloor &straight = defaults.straight_floor, &bent = defaults.curved_floor;
  const auto floor_default = [&](double a, double b) { return cv::format("(default %g; with --curved %g)", a, b); };
  cmd->add_option("--half-width-m", a->half_width_m,
                  "Width of floor the rows are fitted over, either side of the camera, m " +
                      floor_default(straight.half_width_m, bent.half_width_m))
      ->check(CLI::Range(0.1, 20.0));
  cmd->add_option("--depth-m", a->depth_m,
                  "Floor depth the rows are fitted over, m " + floor_default(straight.depth_m, bent.depth_m))
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-range-m", a->max_range_m,
                  "Never use floor farther than this, m " + floor_default(straight.max_range_m, bent.max_range_m))
      ->check(CLI::Range(0.1, 100.0));
  cmd->add_option("--max-footprint-m", a->max_footprint_m,
                  "Nor floor where one image row spans more than this, m " +
                      floor_default(straight.max_footprint_m, bent.max_footprint_m))
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--curved", a->curved,
                "Let rows bend: one bend for all rows over the whole floor, kept when its sagitta exceeds 5 % of the spacing");
  cmd->add_flag("--straddle", a->straddle, "Navigate along the nearest row instead of between two rows");
  cmd->add_flag("--no-fill-rows", a->no_fill_rows,
                "No line where a row beside the camera is not seen (default: placed from the pitch of three or more "
                "others, between rows seen either side, e.g. a red-leaf variety that --factor does not see)");
  auto* stems = cmd->add_flag("--stems", a->stems,
                               "Always fit the rows to the plants' stems up to 4.5 m ahead (rosette crops such as maize). "
                               "Default: the stems only where a pixel spans at most 6 mm of floor 4.5 m ahead (e.g. "
                               "1280 x 720 from 1 m at 25 degrees) and the plants are blades, not solid heads; the "
                               "leaf mass otherwise");
  cmd->add_flag("--no-stems", a->no_stems, "Always fit the rows to the plants' leaf mass, whatever the resolution")
      ->excludes(stems);
  cmd->add_flag("--csv", a->csv, "Print CSV: frame,row,u_top,v_top,u_bottom,v_bottom,lateral_m,heading_deg");
  cmd->add_option("--csv-file", a->csv_file, "Also write that CSV to this file");
  cmd->callback([&context, a] {
    const seg::SegmentOptions seg_options = make_segment_options(a->seg);
    seg::RowOptions options;
    options.spacing_hint_m = a->spacing_m;
    options.curved = a->curved;
    seg::RowFloor& floor = options.active_floor();
    floor.half_width_m = a->half_width_m.value_or(floor.half_width_m);
    floor.depth_m = a->depth_m.value_or(floor.depth_m);
    floor.max_range_m = a->max_range_m.value_or(floor.max_range_m);
    floor.max_footprint_m = a->max_footprint_m.value_or(floor.max_footprint_m);
    options.stems = a->stems ? seg::RowStems::On : a->no_stems ? seg::RowStems::Off : seg::RowStems::Auto;
    options.nav = a->straddle ? seg::RowNavMode::Straddle : seg::RowNavMode::Between;
    options.fill_missing_rows = !a->no_fill_rows;
    std::optional<seg::GroundCamera> calibrated;
    const std::optional<seg::SceneSetup> scene = seg::read_scene_setup(a->calib);
    const bool scene_pose = scene && scene->camera_height_m > 0;
    if (scene && scene->pose_rejected && (!a->camera_height_m || !a->tilt_deg))
      std::cerr << "warning: " << a->calib
                << " has camera_height_m and tilt_deg that are not a camera over the floor (both needed, height > 0, "
                   "|tilt| < 89 degrees); using --camera-height/--tilt-deg or 1 m and 25 degrees\n";
    if (scene && scene->curvature_per_m != 0 && !a->curved)
      std::cerr << "note: " << a->calib << " says its rows bend (curvature_per_m " << scene->curvature_per_m
                << "); --curved fits the bend\n";
    const double camera_height_m = a->camera_height_m.value_or(scene_pose ? scene->camera_height_m : 1.0);
    const double tilt_deg = a->tilt_deg.value_or(scene_pose ? scene->tilt_deg : 25.0);
    if (!a->calib.empty()) calibrated = seg::read_ground_camera(a->calib, camera_height_m, tilt_deg);
    const std::unique_ptr<dataset::Capture> source = open_input(a->input);
    const std::optional<std::int64_t> size = source->size();
    const bool video = source->kind() == dataset::CaptureKind::Video;
    std::ostringstream csv;
    csv << "frame,row,u_top,v_top,u_bottom,v_bottom,lateral_m,heading_deg\n";
    int count = 0, found = 0, stem_frames = 0, filled_frames = 0;
    double stem_pixel_m = 0, thickness_sum_m = 0, near_m = 0, far_m = 0;
    int thickness_frames = 0;
    double sum_lat = 0, sum_lat2 = 0, sum_head = 0, sum_head2 = 0, sum_spacing = 0, sum_rows = 0, sum_ms = 0;
    for (std::int64_t i = 0; !size || i < *size; ++i) {
      dataset::Frame f;
      if (size) {
        f = source->read(i);
      } else {
        try {  // a stream without a frame count: its end is the first frame that does not come
          f = source->read(i);
        } catch (const Error&) {
          break;
        }
      }
      const cv::Mat& frame = f.image;
      const std::string name = video ? std::to_string(static_cast<long long>(f.index)) : f.name;
      ++count;
      const seg::GroundCamera camera =
          calibrated ? *calibrated
                     : seg::ground_camera_from_fov(frame.cols, frame.rows, a->fov_deg, camera_height_m, tilt_deg);
      const seg::SegmentResult s = seg::segment_fast(frame, seg_options);
      const seg::RowsResult r = seg::detect_rows(s.mask, camera, options);
      sum_ms += s.total_ms + r.total_ms;
      stem_frames += r.used_stems ? 1 : 0;
      stem_pixel_m = r.stem_pixel_m;
      near_m = r.near_m;
      far_m = r.far_m;
      if (r.plant_thickness_m > 0) {
        thickness_sum_m += r.plant_thickness_m;
        ++thickness_frames;
      }
      for (size_t k = 0; k < r.rows.size(); ++k) {
        csv << name << "," << k << ",";
        csv_ends(csv, r.rows[k]);
        csv << ",,\n";
      }
      sum_rows += static_cast<double>(r.rows.size());
      if (r.found) {
        ++found;
        filled_frames += r.filled_rows > 0 ? 1 : 0;
        csv << name << ",nav,";
        csv_ends(csv, r.nav);
        csv << "," << std::setprecision(5) << r.ground.lateral_m << "," << r.ground.heading_deg << "\n";
        sum_lat += r.ground.lateral_m;
        sum_lat2 += r.ground.lateral_m * r.ground.lateral_m;
        sum_head += r.ground.heading_deg;
        sum_head2 += r.ground.heading_deg * r.ground.heading_deg;
        sum_spacing += r.spacing_m;
      } else {
        csv << name << ",nav,,,,,,\n";
        std::cerr << "frame " << name << ": " << r.reason << "\n";
      }
    }
    require(count > 0, "no frames read from " + a->input);
    if (!a->csv_file.empty()) io::write_file_atomic(a->csv_file, csv.str());
    std::ostream& summary = a->csv ? std::cerr : std::cout;
    if (a->csv) std::cout << csv.str();
    summary << "frames " << count << ", navigation line in " << found
            << (filled_frames > 0 ? cv::format(" (%d beside a row filled in from the pitch)", filled_frames) : std::string())
            << ", rows per frame " << std::fixed
            << std::setprecision(2) << sum_rows / count << ", ms per frame " << std::setprecision(3) << sum_ms / count
            << cv::format(", floor %.2f-%.2f m ahead and %.2f m either side", near_m, far_m, options.active_floor().half_width_m)
            << ", fitted to the stems in " << stem_frames << " (" << seg::to_string(options.stems) << "; a pixel spans "
            << std::setprecision(2) << 100 * stem_pixel_m << " cm of floor " << options.stem_depth_m << " m ahead"
            << (thickness_frames > 0 ? cv::format(", plants %.2f cm thick", 100 * thickness_sum_m / thickness_frames) : std::string())
            << ")\n";
    if (found > 0) {
      const double n = found, ml = sum_lat / n, mh = sum_head / n;
      summary << std::setprecision(4) << "spacing_mean_m=" << sum_spacing / n << " lateral_mean_m=" << ml
              << " lateral_std_m=" << std::sqrt(std::max(0.0, sum_lat2 / n - ml * ml)) << std::setprecision(3)
              << " heading_mean_deg=" << mh << " heading_std_deg=" << std::sqrt(std::max(0.0, sum_head2 / n - mh * mh))
              << "\n";
    }
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
