#include "app/shell/demo_workspace.h"

#include <algorithm>

#include "core/io/workspace.h"

namespace furrow::app {

namespace fs = std::filesystem;

namespace {

// Bump when the demo's contents change so old copies are regenerated.
constexpr int kDemoVersion = 1;
constexpr const char* kOpencvData = "/usr/share/doc/opencv-doc/examples/data";

bool demo_is_current(const fs::path& dir) {
  try {
    const io::Workspace w = io::Workspace::load(dir);
    return !w.datasets.empty() && w.datasets.front().meta.value("demo_version", 0) == kDemoVersion;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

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
  w.save();
  log.info("wrote the demo workspace to " + dir.string());
}

}  // namespace furrow::app
