#include "app/shell/demo_workspace.h"

#include <algorithm>

#include "app/shell/demo_stereo_field.h"
#include "core/io/workspace.h"
#include "core/synth/capture_set.h"
#include "core/synth/farm_dataset.h"
#include "core/synth/lidar_board_scene.h"

namespace furrow::app {

namespace fs = std::filesystem;

namespace {

// Bump when the demo's contents change so old copies are regenerated.
constexpr int kDemoVersion = 6;  // 4: the stereo field scene (Features depth CDF), the camera-LiDAR set from the one simulator; 5: its boards rolled and nearer; 6: maize rows
constexpr const char* kOpencvData = "/usr/share/doc/opencv-doc/examples/data";

bool demo_is_current(const fs::path& dir) {
  try {
    const io::Workspace w = io::Workspace::load(dir);
    return !w.datasets.empty() && w.datasets.front().meta.value("demo_version", 0) == kDemoVersion;
  } catch (const std::exception&) {
    return false;
  }
}

constexpr const char* kSimulatedTag = "simulated";

}  // namespace

bool demo_needs_simulated_data(const io::Workspace& w) {
  return std::none_of(w.datasets.begin(), w.datasets.end(),
                      [](const io::Dataset& d) { return d.meta.value(kSimulatedTag, false); });
}

std::vector<io::Dataset> write_simulated_demo_data(const fs::path& dir, const Progress& progress) {
  std::vector<io::Dataset> out;
  auto listed = [&](const fs::path& folder, const std::string& prefix) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(folder))
      if (e.path().extension() == ".png" && e.path().filename().string().rfind(prefix, 0) == 0)
        files.push_back(fs::relative(e.path(), dir).string());
    std::sort(files.begin(), files.end());
    return files;
  };

  // A mono set with the captures a technician gets wrong: blur, board cut off, board missed.
  synth::MonoSetOptions mono;
  mono.plan.views = 14;
  mono.plan.motion_blur_views = 1;
  mono.plan.partly_outside_views = 1;
  mono.plan.no_board_views = 1;
  mono.seed = 7;
  const fs::path mono_dir = dir / "sim-mono";
  synth::write_mono_set(mono, mono_dir, progress.sub(0.0, 0.4));
  io::Dataset m;
  m.name = "simulated 720p camera";
  m.kind = io::DatasetKind::ImageSet;
  m.files = listed(mono_dir, "view_");
  m.meta = {{"board", std::to_string(mono.board.cols) + "x" + std::to_string(mono.board.rows)},
            {"square_size_m", mono.board.square_size_m},
            {"truth", fs::relative(mono_dir / "truth.yaml", dir).string()},
            {kSimulatedTag, true},
            {"demo_version", kDemoVersion}};
  out.push_back(m);

  synth::StereoSetOptions stereo;
  stereo.plan.views = 10;
  stereo.seed = 8;
  const fs::path stereo_dir = dir / "sim-stereo";
  synth::write_stereo_set(stereo, stereo_dir, progress.sub(0.4, 0.8));
  io::Dataset s;
  s.name = "simulated stereo rig";
  s.kind = io::DatasetKind::StereoPairs;
  s.files = listed(stereo_dir, "left_");
  s.right_files = listed(stereo_dir, "right_");
  s.meta = {{"board", std::to_string(stereo.board.cols) + "x" + std::to_string(stereo.board.rows)},
            {"square_size_m", stereo.board.square_size_m},
            {"truth", fs::relative(stereo_dir / "truth.yaml", dir).string()},
            {kSimulatedTag, true},
            {"demo_version", kDemoVersion}};
  out.push_back(s);

  // A farm scene rendered with ground-truth masks, listed as an image set the Segmentation panel opens.
  auto farm_set = [&](const std::string& name, const std::string& folder, const synth::FarmDatasetOptions& options,
                      const std::string& factor, const Progress& part) {
    const fs::path sub = dir / folder;
    synth::write_farm_dataset(sub, options, part);
    io::Dataset d;
    d.name = name;
    d.kind = io::DatasetKind::ImageSet;
    d.files = listed(sub / "images", "");
    d.meta = {{"masks", fs::relative(sub / "masks", dir).string()},
              {"truth", fs::relative(sub / "truth.yaml", dir).string()},
              {"factor", factor},
              {kSimulatedTag, true},
              {"demo_version", kDemoVersion}};
    out.push_back(d);
  };

  // A poultry-house aisle walked with known offsets and headings.
  synth::FarmDatasetOptions aisle;
  aisle.kind = synth::FarmSceneKind::Aisle;
  aisle.seed = 9;
  aisle.poses = synth::pair_poses({0.0, 0.05, 0.10, 0.15, -0.10, -0.05, 0.0, 0.08},
                                  {0.0, 2.0, 0.0, 5.0, -5.0, 10.0, -8.0, 3.0}, 0, aisle.seed, 2.5);
  farm_set("simulated poultry aisle", "sim-aisle", aisle, "4B-3R-2G", progress.sub(0.8, 0.85));

  // Maize rows 0.65 m apart seen from 1 m up at 25 degrees, for the crop-row navigation line
  // (the Segmentation panel switches to crop rows from the scene in truth.yaml).
  synth::FarmDatasetOptions maize;
  maize.kind = synth::FarmSceneKind::Rows;
  maize.seed = 7;
  maize.rows.camera.width = 480;  // the rows' figures hold from 320 x 180 up; small renders fast
  maize.rows.camera.height = 270;
  maize.poses = synth::pair_poses({0.0, 0.06, -0.08, 0.12, -0.04, 0.03, -0.12, 0.08},
                                  {0.0, 3.0, -4.0, 6.0, 8.0, -7.0, 2.0, -2.0}, 0, maize.seed, 4 * maize.rows.plant_spacing_m);
  farm_set("simulated maize rows", "sim-maize", maize, "2G-R-B", progress.sub(0.85, 0.9));

  // A VLP-16 and a camera looking at a board on a stand between maize stems.
  synth::LidarCalSceneOptions lidar;
  lidar.poses = 3;  // the fewest poses the Camera-LiDAR solver accepts
  lidar.seed = 10;
  lidar.field = true;  // stones and maize rows: the overlay's obstacles
  const fs::path lidar_dir = dir / "sim-lidar";
  progress.report(0.9, "simulating the camera + VLP-16 poses");
  synth::write_lidar_cal_set(lidar, lidar_dir);
  io::Dataset c;
  c.name = "simulated VLP-16 scans";
  c.kind = io::DatasetKind::CloudFrames;
  for (const auto& e : fs::directory_iterator(lidar_dir))
    if (e.path().extension() == ".pcd") c.files.push_back(fs::relative(e.path(), dir).string());
  std::sort(c.files.begin(), c.files.end());
  c.meta = {{"truth", fs::relative(lidar_dir / "truth.yaml", dir).string()}, {kSimulatedTag, true}, {"demo_version", kDemoVersion}};
  out.push_back(c);
  // The same two poses as image + cloud pairs (the images beside their scans) for Camera-LiDAR.
  io::Dataset pairs;
  pairs.name = "simulated camera + VLP-16";
  pairs.kind = io::DatasetKind::ImageSet;
  pairs.files = listed(lidar_dir, "image_");
  pairs.meta = {{"clouds", fs::relative(lidar_dir, dir).string()}, {"truth", fs::relative(lidar_dir / "truth.yaml", dir).string()},
                {"board", "8x5"}, {"square_size_m", 0.1}, {"board_margin_m", lidar.board.chessboard.margin_m}, {kSimulatedTag, true}, {"demo_version", kDemoVersion}};
  out.push_back(pairs);
  progress.report(1.0, "done");
  return out;
}

void ensure_demo_workspace(const fs::path& dir, Log& log) {
  if (demo_is_current(dir)) return;
  fs::create_directories(dir);
  io::Workspace w = io::Workspace::create(dir);
  w.title = "Furrow demo";
  // The real chessboard pairs of Debian's opencv-doc: 9x6 inner corners, 25 mm squares.
  std::vector<fs::path> lefts, rights;
  for (int i = 1; i <= 14; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "left%02d.jpg", i);
    const fs::path l = fs::path(kOpencvData) / name;
    std::snprintf(name, sizeof name, "right%02d.jpg", i);
    const fs::path r = fs::path(kOpencvData) / name;
    if (fs::exists(l) && fs::exists(r)) lefts.push_back(l), rights.push_back(r);
  }
  if (!lefts.empty()) {
    io::Dataset mono;
    mono.name = "opencv left camera";
    mono.kind = io::DatasetKind::ImageSet;
    for (const fs::path& p : lefts) mono.files.push_back(w.relative(p));
    mono.meta = {{"board", "9x6"}, {"square_size_m", 0.025}, {"demo_version", kDemoVersion}};
    w.add_dataset(mono);
    io::Dataset stereo;
    stereo.name = "opencv stereo pairs";
    stereo.kind = io::DatasetKind::StereoPairs;
    for (size_t i = 0; i < lefts.size(); ++i) {
      stereo.files.push_back(w.relative(lefts[i]));
      stereo.right_files.push_back(w.relative(rights[i]));
    }
    stereo.meta = {{"board", "9x6"}, {"square_size_m", 0.025}, {"demo_version", kDemoVersion}};
    w.add_dataset(stereo);
  } else {
    log.warn("opencv-doc is not installed: the demo has no real chessboard images (apt-get install opencv-doc)");
    io::Dataset empty;
    empty.name = "no demo images";
    empty.meta = {{"demo_version", kDemoVersion}};
    w.add_dataset(empty);
  }
  // Rectified field pairs with exact depth and their rig's calibration (Features panel depth CDF).
  try {
    add_stereo_field_demo(w, dir / "sim-field", kDemoVersion);
  } catch (const std::exception& e) {
    log.warn(std::string("the demo has no stereo field scene: ") + e.what());
  }
  w.save();
  log.info("wrote the demo workspace to " + dir.string());
}

}  // namespace furrow::app
