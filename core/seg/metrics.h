// Segmentation metrics as the poultry-house paper defines them (section 2.4.1): PA, CPA for the
// class of interest, MPA over the two classes, IoU of the class and MIoU over the two classes.
// Masks of either polarity are read with class_mask().
#pragma once
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace furrow::seg {

// Pixel counts of one comparison; "positive" is the class of interest (road or plant).
struct Confusion {
  int64_t tp = 0, fp = 0, fn = 0, tn = 0;
  Confusion& operator+=(const Confusion& o) {
    tp += o.tp;
    fp += o.fp;
    fn += o.fn;
    tn += o.tn;
    return *this;
  }
  int64_t total() const { return tp + fp + fn + tn; }
};

struct Metrics {
  double pa = 0;    // (TP + TN) / all pixels
  double cpa = 0;   // class pixel accuracy of the class: TP / (TP + FP)  (precision; see docs)
  double mpa = 0;   // mean of the per-class pixel accuracies: (TP/(TP+FP) + TN/(TN+FN)) / 2
  double iou = 0;   // TP / (TP + FP + FN)
  double miou = 0;  // (IoU of the class + TN / (TN + FN + FP)) / 2
};

// A class mask (255 = class) from a mask file's pixels: positive = 255 means pixels > 127 are
// the class; positive = 0 means pixels <= 127 are. Throws furrow::Error for other values.
cv::Mat class_mask(const cv::Mat& mask_pixels, int positive);

// Both CV_8U of one size, nonzero = class. Throws furrow::Error on a size or type mismatch.
Confusion confusion(const cv::Mat& predicted, const cv::Mat& truth);

// A ratio with an empty denominator counts as 1 (nothing to get wrong), so an image without
// any class pixels that is predicted empty scores perfectly rather than NaN.
Metrics metrics_from(const Confusion& c);

}  // namespace furrow::seg
