#include "core/dataset/image_sets.h"

#include <map>
#include <system_error>

#include "core/dataset/formats.h"
#include "core/seg/metrics.h"
#include "core/util/error.h"

namespace furrow::dataset {

namespace fs = std::filesystem;

std::string to_string(CaptureKind kind) {
  switch (kind) {
    case CaptureKind::Images: return "images";
    case CaptureKind::StereoPairs: return "stereo pairs";
    case CaptureKind::ImagesWithMasks: return "images with masks";
    case CaptureKind::Video: return "video";
    case CaptureKind::Camera: return "camera";
    case CaptureKind::CloudFrames: return "point-cloud frames";
    case CaptureKind::ImageCloudPairs: return "image + cloud pairs";
  }
  return "capture";
}

void check_index(std::int64_t index, std::int64_t size, const std::string& what) {
  require(index >= 0 && index < size, "frame " + std::to_string(index) + " is out of range: " + what + " has " +
                                          std::to_string(size) + " frames");
}

void check_paired(size_t first, size_t second, const std::string& first_what, const std::string& second_what,
                  const std::string& where) {
  require(first > 0, empty_folder_message(first_what + " and " + second_what, where));
  require(first == second, std::to_string(first) + " " + first_what + " but " + std::to_string(second) + " " + second_what +
                               " in " + where + ": they pair up by order, so give as many of each");
}

Frame file_frame(std::int64_t index, const fs::path& file) {
  Frame f;
  f.index = index;
  f.name = file.stem().string();
  f.source = file;
  return f;
}

// ---- ImageSet ----

ImageSet::ImageSet(std::vector<fs::path> files, const std::string& where, ImageSetOptions options)
    : files_(std::move(files)), where_(where), options_(options) {
  require(!files_.empty(), empty_folder_message("images (" + image_extensions_text() + ")", where_));
}

ImageSet ImageSet::from_folder(const fs::path& dir, ImageSetOptions options) {
  return ImageSet(list_images(dir), dir.string(), options);
}

Frame ImageSet::read(std::int64_t index) {
  check_index(index, static_cast<std::int64_t>(files_.size()), where_);
  const fs::path& p = files_[static_cast<size_t>(index)];
  Frame f = file_frame(index, p);
  f.image = read_image_bgr(p);
  if (options_.same_size) {
    if (first_size_.empty()) first_size_ = index == 0 ? f.image.size() : read_image_bgr(files_.front()).size();
    require(f.image.size() == first_size_, size_mismatch_message("image", p, f.image.size(), "image", files_.front(), first_size_) +
                                               ": all captures of one camera must have one size");
  }
  return f;
}

std::string ImageSet::describe() const { return std::to_string(files_.size()) + " images in " + where_; }

// ---- StereoPairs ----

StereoPairs::StereoPairs(std::vector<fs::path> left, std::vector<fs::path> right, const std::string& where)
    : left_(std::move(left)), right_(std::move(right)), where_(where) {
  check_paired(left_.size(), right_.size(), "left images", "right images", where_);
}

Frame StereoPairs::read(std::int64_t index) {
  check_index(index, static_cast<std::int64_t>(left_.size()), where_);
  const size_t i = static_cast<size_t>(index);
  Frame f = file_frame(index, left_[i]);
  f.right_source = right_[i];
  f.image = read_image_bgr(left_[i]);
  f.right = read_image_bgr(right_[i]);
  require(f.image.size() == f.right.size(),
          size_mismatch_message("left image", left_[i], f.image.size(), "right image", right_[i], f.right.size()));
  return f;
}

std::string StereoPairs::describe() const { return std::to_string(left_.size()) + " stereo pairs in " + where_; }

// ---- ImageMaskSet ----

std::vector<fs::path> match_masks_by_stem(const std::vector<fs::path>& images, const fs::path& masks_dir) {
  std::map<std::string, fs::path> by_stem;
  std::error_code ec;
  if (!masks_dir.empty() && fs::is_directory(masks_dir, ec))
    for (const auto& e : fs::directory_iterator(masks_dir, ec))
      if (e.is_regular_file(ec) && is_image_file(e.path())) by_stem[e.path().stem().string()] = e.path();
  std::vector<fs::path> out;
  out.reserve(images.size());
  for (const fs::path& p : images) {
    auto it = by_stem.find(p.stem().string());
    out.push_back(it == by_stem.end() ? fs::path() : it->second);
  }
  return out;
}

ImageMaskSet::ImageMaskSet(std::vector<fs::path> images, std::vector<fs::path> masks, const std::string& where,
                           MaskSetOptions options)
    : images_(std::move(images)), masks_(std::move(masks)), where_(where), options_(options) {
  require(options_.positive == 255 || options_.positive == 0,
          "mask positive value must be 255 or 0, got " + std::to_string(options_.positive));
  require(!images_.empty(), empty_folder_message("images (" + image_extensions_text() + ")", where_));
  require(images_.size() == masks_.size(), "internal: " + std::to_string(images_.size()) + " images but " +
                                               std::to_string(masks_.size()) + " mask entries for " + where_);
  if (options_.require_masks)
    for (size_t i = 0; i < images_.size(); ++i) require(!masks_[i].empty(), missing_mask_message(images_[i], where_));
}

ImageMaskSet ImageMaskSet::from_folders(const fs::path& images_dir, const fs::path& masks_dir, MaskSetOptions options) {
  std::vector<fs::path> images = list_images(images_dir);
  std::error_code ec;
  require(fs::is_directory(masks_dir, ec), "not a folder: " + masks_dir.string() + " (give the folder of ground-truth masks)");
  std::vector<fs::path> masks = match_masks_by_stem(images, masks_dir);
  if (options.require_masks)
    for (size_t i = 0; i < images.size(); ++i) require(!masks[i].empty(), missing_mask_message(images[i], masks_dir));
  return ImageMaskSet(std::move(images), std::move(masks), masks_dir.string(), options);
}

size_t ImageMaskSet::masks_found() const {
  size_t n = 0;
  for (const fs::path& m : masks_) n += m.empty() ? 0 : 1;
  return n;
}

Frame ImageMaskSet::read(std::int64_t index) {
  check_index(index, static_cast<std::int64_t>(images_.size()), where_);
  const size_t i = static_cast<size_t>(index);
  Frame f = file_frame(index, images_[i]);
  f.image = read_image_bgr(images_[i]);
  if (!masks_[i].empty()) {
    const cv::Mat raw = read_image_gray(masks_[i], "mask");
    require(raw.size() == f.image.size(), size_mismatch_message("mask", masks_[i], raw.size(), "its image", images_[i], f.image.size()));
    f.truth = seg::class_mask(raw, options_.positive);
  }
  return f;
}

std::string ImageMaskSet::describe() const {
  return std::to_string(images_.size()) + " images (" + std::to_string(masks_found()) + " with masks) in " + where_;
}

}  // namespace furrow::dataset
