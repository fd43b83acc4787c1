// Integral image with 64-bit sums: box sums of any size in four look-ups, the basis of SURF's
// box filters. 64-bit because a 32-bit sum of 8-bit pixels overflows past 16.8 Mpixel.
#pragma once
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace furrow::features {

class IntegralImage {
 public:
  IntegralImage() = default;
  // `gray` is CV_8UC1; throws furrow::Error otherwise.
  explicit IntegralImage(const cv::Mat& gray);

  int width() const { return width_; }    // of the image (the table is one larger each way)
  int height() const { return height_; }
  int64_t stride() const { return width_ + 1; }
  const int64_t* data() const { return table_.data(); }
  // Sum of the pixels x0 <= x < x0 + w, y0 <= y < y0 + h; the box must lie inside the image.
  int64_t box(int x0, int y0, int w, int h) const {
    const int64_t* top = table_.data() + static_cast<int64_t>(y0) * stride() + x0;
    const int64_t* bottom = top + static_cast<int64_t>(h) * stride();
    return bottom[w] - bottom[0] - top[w] + top[0];
  }
  bool contains(int x0, int y0, int w, int h) const {
    return x0 >= 0 && y0 >= 0 && x0 + w <= width_ && y0 + h <= height_;
  }

 private:
  int width_ = 0, height_ = 0;
  std::vector<int64_t> table_;
};

}  // namespace furrow::features
