// Integral image: one pass of running row sums added to the row above.
#include "core/features/integral_image.h"

#include "core/util/error.h"

namespace furrow::features {

IntegralImage::IntegralImage(const cv::Mat& gray) {
  require(!gray.empty(), "integral image: the image is empty");
  require(gray.type() == CV_8UC1, "integral image: expected an 8-bit single-channel image");
  width_ = gray.cols;
  height_ = gray.rows;
  table_.assign(static_cast<size_t>(width_ + 1) * static_cast<size_t>(height_ + 1), 0);
  for (int y = 0; y < height_; ++y) {
    const uint8_t* row = gray.ptr<uint8_t>(y);
    const int64_t* above = table_.data() + static_cast<int64_t>(y) * stride();
    int64_t* out = table_.data() + static_cast<int64_t>(y + 1) * stride();
    int64_t run = 0;
    for (int x = 0; x < width_; ++x) {
      run += row[x];
      out[x + 1] = above[x + 1] + run;
    }
  }
}

}  // namespace furrow::features
