// Captures with point clouds: cloud frames (one scan per file) and image + cloud pairs (one
// camera image and one LiDAR scan per pose, for camera-LiDAR calibration). Clouds are read by
// core/cloud's reader (furrow::cloud::read_cloud: PCD, PLY, KITTI .bin), which checks every
// file against its bytes.
#pragma once
#include <filesystem>
#include <vector>

#include "core/dataset/capture.h"

namespace furrow::dataset {

class CloudFrames : public Capture {
 public:
  // Throws when `files` is empty or a file is not a cloud format (.pcd .ply .bin).
  CloudFrames(std::vector<std::filesystem::path> files, const std::string& where);
  static CloudFrames from_folder(const std::filesystem::path& dir);
  CaptureKind kind() const override { return CaptureKind::CloudFrames; }
  std::optional<std::int64_t> size() const override { return static_cast<std::int64_t>(files_.size()); }
  Frame read(std::int64_t index) override;  // frame.cloud
  std::string describe() const override;
  const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  std::vector<std::filesystem::path> files_;
  std::string where_;
};

class ImageCloudPairs : public Capture {
 public:
  // images[i] was taken with clouds[i]; throws when the counts differ or there is no pair.
  ImageCloudPairs(std::vector<std::filesystem::path> images, std::vector<std::filesystem::path> clouds, const std::string& where);
  // Images of `images_dir` matched by file stem to clouds of `clouds_dir` (image_007.png <-> image_007.pcd);
  // throws naming the first image without a cloud.
  static ImageCloudPairs from_folders(const std::filesystem::path& images_dir, const std::filesystem::path& clouds_dir);
  CaptureKind kind() const override { return CaptureKind::ImageCloudPairs; }
  std::optional<std::int64_t> size() const override { return static_cast<std::int64_t>(images_.size()); }
  Frame read(std::int64_t index) override;  // frame.image and frame.cloud
  std::string describe() const override;
  const std::vector<std::filesystem::path>& image_files() const { return images_; }
  const std::vector<std::filesystem::path>& cloud_files() const { return clouds_; }

 private:
  std::vector<std::filesystem::path> images_, clouds_;
  std::string where_;
};

}  // namespace furrow::dataset
