// Confusion counts and the paper's metrics.
#include "core/seg/metrics.h"

#include <opencv2/core.hpp>

#include "core/util/error.h"

namespace furrow::seg {
namespace {
// zero_division = 0, as torchmetrics and scikit-learn default to.
double ratio(int64_t num, int64_t den) { return den == 0 ? 0.0 : static_cast<double>(num) / static_cast<double>(den); }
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
  require(c.tp >= 0 && c.fp >= 0 && c.fn >= 0 && c.tn >= 0, "confusion counts must not be negative");
  require(c.total() > 0, "no pixels to score: the confusion is empty");
  Metrics m;
  m.class_present = c.tp + c.fp + c.fn > 0;
  m.background_present = c.tn + c.fn + c.fp > 0;
  m.pa = ratio(c.tp + c.tn, c.total());
  m.cpa = ratio(c.tp, c.tp + c.fp);
  m.iou = ratio(c.tp, c.tp + c.fp + c.fn);
  const double cpa_background = ratio(c.tn, c.tn + c.fn);
  const double iou_background = ratio(c.tn, c.tn + c.fn + c.fp);
  // At least one of the two classes is present in a non-empty confusion.
  const int present = (m.class_present ? 1 : 0) + (m.background_present ? 1 : 0);
  m.mpa = ((m.class_present ? m.cpa : 0.0) + (m.background_present ? cpa_background : 0.0)) / present;
  m.miou = ((m.class_present ? m.iou : 0.0) + (m.background_present ? iou_background : 0.0)) / present;
  return m;
}

}  // namespace furrow::seg
