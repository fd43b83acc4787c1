// Reading the images and masks the feature commands and panel take: one place that names the
// file in every error and checks a mask against its image.
#pragma once
#include <filesystem>

#include <opencv2/core.hpp>

namespace furrow::features {

// 8-bit grey image; throws furrow::Error naming the file when it cannot be read.
cv::Mat read_gray_image(const std::filesystem::path& path);
// Mask as CV_8UC1 (nonzero = use); must have `size`. Throws naming the file otherwise.
cv::Mat read_mask(const std::filesystem::path& path, cv::Size size);

}  // namespace furrow::features
