// Captures made of image files: an image set (one camera), stereo pairs (left/right files
// matched by order) and an image + mask set (ground-truth masks matched by file stem). Files
// are decoded when a frame is read, so opening a set of a thousand images costs a listing.
#pragma once
#include <filesystem>
#include <vector>

#include "core/dataset/capture.h"

namespace furrow::dataset {

struct ImageSetOptions {
  // Refuse a frame whose size differs from frame 0's (one camera's captures for calibration).
  bool same_size = false;
};

class ImageSet : public Capture {
 public:
  // Throws empty_folder_message when `files` is empty (`where` names the folder or dataset).
  ImageSet(std::vector<std::filesystem::path> files, const std::string& where, ImageSetOptions options = {});
  // All images of a folder, sorted by name.
  static ImageSet from_folder(const std::filesystem::path& dir, ImageSetOptions options = {});

  CaptureKind kind() const override { return CaptureKind::Images; }
  std::optional<std::int64_t> size() const override { return static_cast<std::int64_t>(files_.size()); }
  Frame read(std::int64_t index) override;
  std::string describe() const override;
  const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  std::vector<std::filesystem::path> files_;
  std::string where_;
  ImageSetOptions options_;
  cv::Size first_size_;  // frame 0's size once known (same_size)
};

class StereoPairs : public Capture {
 public:
  // left[i] pairs with right[i]; throws when the counts differ or there is no pair.
  StereoPairs(std::vector<std::filesystem::path> left, std::vector<std::filesystem::path> right, const std::string& where);
  CaptureKind kind() const override { return CaptureKind::StereoPairs; }
  std::optional<std::int64_t> size() const override { return static_cast<std::int64_t>(left_.size()); }
  // Both images; throws size_mismatch_message when left and right differ in size.
  Frame read(std::int64_t index) override;
  std::string describe() const override;
  const std::vector<std::filesystem::path>& left_files() const { return left_; }
  const std::vector<std::filesystem::path>& right_files() const { return right_; }

 private:
  std::vector<std::filesystem::path> left_, right_;
  std::string where_;
};

struct MaskSetOptions {
  int positive = 255;         // mask value of the class: 255 (white = class) or 0
  bool require_masks = true;  // every image needs a mask (evaluation); false: frames without one have no truth
};

class ImageMaskSet : public Capture {
 public:
  // masks[i] is the mask of images[i]; an empty path means "none" (allowed only without require_masks).
  ImageMaskSet(std::vector<std::filesystem::path> images, std::vector<std::filesystem::path> masks, const std::string& where,
               MaskSetOptions options = {});
  // Images of `images_dir`, each matched by file stem to a mask image of `masks_dir`.
  static ImageMaskSet from_folders(const std::filesystem::path& images_dir, const std::filesystem::path& masks_dir,
                                   MaskSetOptions options = {});

  CaptureKind kind() const override { return CaptureKind::ImagesWithMasks; }
  std::optional<std::int64_t> size() const override { return static_cast<std::int64_t>(images_.size()); }
  // The image and, when it has one, its class mask; throws when the mask's size differs from the image's.
  Frame read(std::int64_t index) override;
  std::string describe() const override;
  const std::vector<std::filesystem::path>& image_files() const { return images_; }
  const std::vector<std::filesystem::path>& mask_files() const { return masks_; }
  size_t masks_found() const;
  int positive() const { return options_.positive; }

 private:
  std::vector<std::filesystem::path> images_, masks_;
  std::string where_;
  MaskSetOptions options_;
};

// Mask files by stem (no throw: a missing folder has no masks). Used to match images to masks.
std::vector<std::filesystem::path> match_masks_by_stem(const std::vector<std::filesystem::path>& images,
                                                       const std::filesystem::path& masks_dir);

}  // namespace furrow::dataset
