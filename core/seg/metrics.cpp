// Confusion counts and the paper's metrics.
#include "core/seg/metrics.h"

#include <opencv2/core.hpp>

#include "core/util/error.h"

namespace furrow::seg {
namespace {
double ratio(int64_t num, int64_t den) { return den == 0 ? 1.0 : static_cast<double>(num) / static_cast<double>(den); }
}  // namespace

cv::Mat class_mask(const cv::Mat& mask_pixels, int positive) {
  require(!mask_pixels.empty(), "empty ground-truth mask");
  require(positive == 255 || positive == 0, "--positive must be 255 or 0, got " + std::to_string(positive));
  cv::Mat grey = mask_pixels;
  if (grey.channels() != 1) cv::extractChannel(mask_pixels, grey, 0);
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  cv::Mat out;
  cv::compare(grey, 127, out, positive == 255 ? cv::CMP_GT : cv::CMP_LE);
  return out;
}

Confusion confusion(const cv::Mat& predicted, const cv::Mat& truth) {
  require(predicted.size() == truth.size(), "mask sizes differ: predicted " + std::to_string(predicted.cols) + "x" +
                                                std::to_string(predicted.rows) + ", ground truth " +
                                                std::to_string(truth.cols) + "x" + std::to_string(truth.rows));
  require(predicted.type() == CV_8UC1 && truth.type() == CV_8UC1, "masks must be 8-bit single channel");
  Confusion c;
  for (int y = 0; y < predicted.rows; ++y) {
    const uint8_t* p = predicted.ptr<uint8_t>(y);
    const uint8_t* t = truth.ptr<uint8_t>(y);
    int64_t tp = 0, pp = 0, tt = 0;
    for (int x = 0; x < predicted.cols; ++x) {
      const int a = p[x] != 0, b = t[x] != 0;
      tp += a & b;
      pp += a;
      tt += b;
    }
    c.tp += tp;
    c.fp += pp - tp;
    c.fn += tt - tp;
    c.tn += predicted.cols - (pp + tt - tp);
  }
  return c;
}

Metrics metrics_from(const Confusion& c) {
  Metrics m;
  m.pa = ratio(c.tp + c.tn, c.total());
  m.cpa = ratio(c.tp, c.tp + c.fp);
  const double cpa_background = ratio(c.tn, c.tn + c.fn);
  m.mpa = (m.cpa + cpa_background) / 2;
  m.iou = ratio(c.tp, c.tp + c.fp + c.fn);
  m.miou = (m.iou + ratio(c.tn, c.tn + c.fn + c.fp)) / 2;
  return m;
}

}  // namespace furrow::seg
