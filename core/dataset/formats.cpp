#include "core/dataset/formats.h"

#include <algorithm>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

#include "core/cloud/cloud_file.h"
#include "core/util/error.h"

namespace furrow::dataset {

namespace fs = std::filesystem;

namespace {

bool listed(const std::vector<std::string>& list, const fs::path& p) {
  const std::string e = lower_extension(p);
  return std::find(list.begin(), list.end(), e) != list.end();
}

std::string joined(const std::vector<std::string>& list) {
  std::string s;
  for (const std::string& e : list) s += (s.empty() ? "" : ", ") + e.substr(1);
  return s;
}

std::string size_text(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

std::vector<fs::path> list_matching(const fs::path& dir, bool (*accept)(const fs::path&), const std::string& what,
                                    const std::string& kinds) {
  std::error_code ec;
  require(fs::is_directory(dir, ec), "not a folder: " + dir.string() + " (give a folder of " + what + ")");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec) && accept(e.path())) out.push_back(e.path());
  require(!ec, "cannot list " + dir.string() + ": " + ec.message());
  std::sort(out.begin(), out.end());
  require(!out.empty(), empty_folder_message(what + " (" + kinds + ")", dir));
  return out;
}

}  // namespace

const std::vector<std::string>& image_extensions() {
  static const std::vector<std::string> list = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"};
  return list;
}
const std::vector<std::string>& video_extensions() {
  static const std::vector<std::string> list = {".mp4", ".avi", ".mkv", ".mov", ".webm"};
  return list;
}
// The cloud readers own their list: what they can read is what counts as a cloud.
std::vector<std::string> cloud_extensions() { return cloud::cloud_extensions(); }

std::vector<std::string> capture_extensions() {
  std::vector<std::string> all = image_extensions();
  for (const std::string& e : video_extensions()) all.push_back(e);
  for (const std::string& e : cloud_extensions()) all.push_back(e);
  return all;
}

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}
bool is_image_file(const fs::path& p) { return listed(image_extensions(), p); }
bool is_video_file(const fs::path& p) { return listed(video_extensions(), p); }
bool is_cloud_file(const fs::path& p) { return cloud::is_cloud_file(p); }
std::string image_extensions_text() { return joined(image_extensions()); }
std::string cloud_extensions_text() { return joined(cloud_extensions()); }

std::vector<fs::path> list_images(const fs::path& dir) { return list_matching(dir, is_image_file, "images", image_extensions_text()); }
std::vector<fs::path> list_clouds(const fs::path& dir) {
  return list_matching(dir, is_cloud_file, "point clouds", cloud_extensions_text());
}

std::string unreadable_message(const std::string& what, const fs::path& file) {
  return "cannot read " + what + " '" + file.string() + "': missing, unreadable or not a supported file";
}
std::string size_mismatch_message(const std::string& what, const fs::path& file, cv::Size size, const std::string& other_what,
                                  const fs::path& other, cv::Size other_size) {
  return what + " '" + file.filename().string() + "' is " + size_text(size) + " but " + other_what + " '" +
         other.filename().string() + "' is " + size_text(other_size) + " (in " + file.parent_path().string() + ")";
}
std::string missing_mask_message(const fs::path& image, const fs::path& masks_dir) {
  return "no mask for image " + image.filename().string() + " in " + masks_dir.string() +
         " (masks are matched by file stem, e.g. images/007.png <-> masks/007.png)";
}
std::string empty_folder_message(const std::string& what, const fs::path& dir) { return "no " + what + " in " + dir.string(); }

cv::Mat read_image_bgr(const fs::path& file) {
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_COLOR);
  require(!m.empty(), unreadable_message("image", file));
  return m;
}
cv::Mat read_image_gray(const fs::path& file, const std::string& what) {
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  require(!m.empty(), unreadable_message(what, file));
  return m;
}

cv::Mat read_image_unchanged(const fs::path& file, const std::string& what) {
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  require(!m.empty(), unreadable_message(what, file));
  return m;
}

}  // namespace furrow::dataset
