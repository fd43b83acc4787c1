#include "app/shell/help_links.h"

#include <array>
#include <system_error>

#include "app/shell/help_pages.h"
#include "core/io/atomic_file.h"

namespace furrow::app {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kMono = "panels/calibration.md";
constexpr std::string_view kStereo = "panels/stereo.md";
constexpr std::string_view kLidar = "panels/camera-lidar.md";
constexpr std::string_view kWorkspace = "panels/workspace.md";
constexpr std::string_view kLog = "panels/log.md";

// The registry. A marker is a fixed piece of the message as the code writes it (a literal, or
// the part of one between the numbers), long enough to match nothing else. Stereo comes before
// mono because "stereo uncertainty could not be computed" contains the mono message; the mono
// warnings of each camera arrive as "left: ..." / "right: ..." and match their mono topic.
const std::array<WarningTopic, 27> kTopics = {{
    {"stereo.no-uncertainty", kStereo, {"stereo uncertainty could not be computed"}},
    {"stereo.pair-excluded", kStereo, {"' not used: "}},
    {"stereo.baseline", kStereo, {"baseline poorly determined"}},
    {"stereo.rectification", kStereo, {"rectified corners differ by"}},
    {"calib.view-outlier", kMono, {" px RMS, far above the others"}},
    {"calib.view-excluded", kMono, {"excluded by hand", "rejected: "}},
    {"calib.fronto-parallel", kMono, {"all boards are nearly fronto-parallel"}},
    {"calib.focal-length", kMono, {"focal length poorly determined", " is poorly determined (sigma above 0.5 %)"}},
    {"calib.principal-point", kMono, {"principal point poorly determined", " is poorly determined (sigma above 1 % of the image)"}},
    {"calib.distortion-zero", kMono, {" is not distinguishable from zero"}},
    {"calib.unobservable", kMono, {"not observable from these views: "}},
    {"calib.no-uncertainty", kMono, {"uncertainty could not be computed", "no uncertainty: the views do not constrain "}},
    {"calib.few-views", kMono, {" views used: 10-20 recommended"}},
    {"calib.coverage", kMono, {" % of the image: distortion is extrapolated"}},
    {"lidar.few-rings", kLidar, {" rings on the board (7 or more recommended)", " poses have fewer than 7 rings on the board"}},
    {"lidar.parallel-boards", kLidar, {"the boards are nearly parallel"}},
    {"lidar.unconstrained", kLidar, {"unconstrained by these poses"}},
    {"lidar.upside-down", kLidar, {"it is mounted upside down"}},
    {"lidar.range-offset", kLidar, {"the LiDAR ranges are off by "}},
    {"lidar.not-solved", kLidar, {"camera-LiDAR calibration: "}},
    {"io.rational-as-plumb-bob", "formats.md", {"read rational_polynomial with k4 = k5 = k6 = 0 as plumb_bob"}},
    {"workspace.autosave-recovered", kWorkspace, {"recovered unsaved changes from the autosave of "}},
    {"workspace.autosave-failed", kWorkspace, {"autosave failed: "}},
    // Shown by the Segmentation panel itself (its status lines), not through a shared list yet.
    {"seg.stale", "panels/segmentation.md", {"settings changed since: compute again"}},
    {"seg.assumed-fov", "panels/segmentation.md", {"assumed 78 deg diagonal FOV"}},
    {"shell.settings", kLog, {"settings not saved: ", "); using defaults", "opencv-doc is not installed"}},
    {"shell.demo-scene", kLog, {"the demo has no stereo field scene: "}},
}};

// Markdown markup a technician does not need in a tooltip: anchors and other tags, `code`,
// **bold**, [text](link) -> text.
std::string plain(std::string_view md) {
  std::string out;
  for (size_t i = 0; i < md.size(); ++i) {
    const char c = md[i];
    if (c == '<') {
      const size_t close = md.find('>', i);
      if (close != std::string_view::npos) {
        i = close;
        continue;
      }
    }
    if (c == '`' || c == '*') continue;
    if (c == ']' && i + 1 < md.size() && md[i + 1] == '(') {
      const size_t close = md.find(')', i);
      if (close != std::string_view::npos) {
        i = close;
        continue;
      }
    }
    if (c == '[') continue;
    out += c;
  }
  const size_t first = out.find_first_not_of(' ');
  if (first == std::string::npos) return {};
  return out.substr(first, out.find_last_not_of(' ') - first + 1);
}

std::string_view line_at(std::string_view text, size_t begin) {
  const size_t end = text.find('\n', begin);
  return text.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin);
}

}  // namespace

std::span<const WarningTopic> warning_topics() { return kTopics; }

const WarningTopic* warning_topic(std::string_view message) {
  for (const WarningTopic& t : kTopics)
    for (std::string_view m : t.markers)
      if (message.find(m) != std::string_view::npos) return &t;
  return nullptr;
}

std::string help_anchor(std::string_view id) { return "<a id=\"" + std::string(id) + "\"></a>"; }

std::vector<fs::path> guide_dirs() {
  std::vector<fs::path> dirs;
  for (const fs::path& panels : help_page_dirs()) dirs.push_back(panels.parent_path());
  return dirs;
}

fs::path find_guide_file(std::string_view page, const std::vector<fs::path>& dirs) {
  for (const fs::path& dir : dirs) {
    std::error_code ec;
    if (fs::is_regular_file(dir / page, ec)) return dir / page;
  }
  return {};
}

std::string help_paragraph_of(std::string_view md, std::string_view id) {
  const std::string anchor = help_anchor(id);
  const size_t at = md.find(anchor);
  if (at == std::string_view::npos) return {};
  const size_t begin = md.rfind('\n', at) == std::string_view::npos ? 0 : md.rfind('\n', at) + 1;
  const std::string_view first = line_at(md, begin);
  if (!first.empty() && first.front() == '|') {
    // A table row: its cells joined, "warning: what to do".
    std::string out;
    size_t cell = 1;
    while (cell < first.size()) {
      const size_t bar = first.find('|', cell);
      const std::string text = plain(first.substr(cell, bar == std::string_view::npos ? std::string_view::npos : bar - cell));
      if (!text.empty()) out += (out.empty() ? "" : ": ") + text;
      if (bar == std::string_view::npos) break;
      cell = bar + 1;
    }
    return out;
  }
  // A paragraph: the anchor's line and those after it up to a blank line (or a heading).
  std::string out;
  for (size_t pos = begin; pos < md.size();) {
    const std::string_view line = line_at(md, pos);
    if (pos != begin && (line.find_first_not_of(' ') == std::string_view::npos || line.front() == '#')) break;
    const std::string text = plain(line);
    if (!text.empty()) out += (out.empty() ? "" : " ") + text;
    pos += line.size() + 1;
  }
  return out;
}

std::string help_paragraph(const fs::path& guide_file, std::string_view id) {
  try {
    return help_paragraph_of(io::read_file(guide_file, 1 << 20), id);
  } catch (const std::exception&) {
    return {};
  }
}

}  // namespace furrow::app
