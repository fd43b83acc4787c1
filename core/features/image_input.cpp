// Image and mask reading for the feature pipeline.
#include "core/features/image_input.h"

#include <opencv2/imgcodecs.hpp>

#include "core/util/error.h"

namespace furrow::features {

cv::Mat read_gray_image(const std::filesystem::path& path) {
  require(std::filesystem::exists(path), "image not found: " + path.string());
  cv::Mat img = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  require(!img.empty(), "cannot read image " + path.string() + " (not an image OpenCV can decode?)");
  return img;
}

cv::Mat read_mask(const std::filesystem::path& path, cv::Size size) {
  require(std::filesystem::exists(path), "mask not found: " + path.string());
  cv::Mat m = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  require(!m.empty(), "cannot read mask " + path.string());
  require(m.size() == size, "mask " + path.string() + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                                " but the image is " + std::to_string(size.width) + "x" + std::to_string(size.height));
  return m;
}

}  // namespace furrow::features
