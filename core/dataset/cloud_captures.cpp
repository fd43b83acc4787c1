#include "core/dataset/cloud_captures.h"

#include <map>
#include <system_error>

#include "core/cloud/cloud_file.h"
#include "core/dataset/formats.h"
#include "core/util/error.h"

namespace furrow::dataset {

namespace fs = std::filesystem;

namespace {
cloud::PointCloud read_cloud(const fs::path& file) {
  std::error_code ec;
  require(fs::is_regular_file(file, ec), unreadable_message("point cloud", file) + " (no such file)");
  return cloud::read_cloud(file).cloud;
}
}  // namespace

CloudFrames::CloudFrames(std::vector<fs::path> files, const std::string& where) : files_(std::move(files)), where_(where) {
  require(!files_.empty(), empty_folder_message("point clouds", where_));
  for (const fs::path& f : files_)
    require(is_cloud_file(f), unreadable_message("point cloud", f) + " (expected one of: " + cloud_extensions_text() + ")");
}

CloudFrames CloudFrames::from_folder(const fs::path& dir) { return CloudFrames(list_clouds(dir), dir.string()); }

Frame CloudFrames::read(std::int64_t index) {
  check_index(index, static_cast<std::int64_t>(files_.size()), where_);
  const fs::path& p = files_[static_cast<size_t>(index)];
  Frame f = file_frame(index, p);
  f.cloud = read_cloud(p);
  return f;
}

std::string CloudFrames::describe() const { return std::to_string(files_.size()) + " point clouds in " + where_; }

ImageCloudPairs::ImageCloudPairs(std::vector<fs::path> images, std::vector<fs::path> clouds, const std::string& where)
    : images_(std::move(images)), clouds_(std::move(clouds)), where_(where) {
  check_paired(images_.size(), clouds_.size(), "images", "point clouds", where_);
  for (const fs::path& f : clouds_)
    require(is_cloud_file(f), unreadable_message("point cloud", f) + " (expected one of: " + cloud_extensions_text() + ")");
}

ImageCloudPairs ImageCloudPairs::from_folders(const fs::path& images_dir, const fs::path& clouds_dir) {
  std::vector<fs::path> images = list_images(images_dir);
  std::map<std::string, fs::path> by_stem;
  for (const fs::path& c : list_clouds(clouds_dir)) by_stem[c.stem().string()] = c;
  std::vector<fs::path> clouds;
  for (const fs::path& i : images) {
    auto it = by_stem.find(i.stem().string());
    require(it != by_stem.end(), "no point cloud for image " + i.filename().string() + " in " + clouds_dir.string() +
                                     " (clouds are matched by file stem, e.g. images/007.png <-> clouds/007.pcd)");
    clouds.push_back(it->second);
  }
  return ImageCloudPairs(std::move(images), std::move(clouds), images_dir.string());
}

Frame ImageCloudPairs::read(std::int64_t index) {
  check_index(index, static_cast<std::int64_t>(images_.size()), where_);
  const size_t i = static_cast<size_t>(index);
  Frame f = file_frame(index, images_[i]);
  f.image = read_image_bgr(images_[i]);
  f.cloud = read_cloud(clouds_[i]);
  return f;
}

std::string ImageCloudPairs::describe() const { return std::to_string(images_.size()) + " image + cloud pairs in " + where_; }

}  // namespace furrow::dataset
