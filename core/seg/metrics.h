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

// Empty classes follow torchmetrics and scikit-learn (see docs/segmentation.md, "Metrics"):
//  - a per-class score whose denominator is zero is 0 (their zero_division default);
//  - a class absent from both truth and prediction is left out of the means MPA and MIoU
//    (torchmetrics' macro average gives it weight 0; scikit-learn's macro average only sees
//    labels present in y_true or y_pred), so a correct empty prediction does not pull the
//    means down, and the class's own CPA and IoU are 0, not a perfect score.
struct Metrics {
  double pa = 0;    // (TP + TN) / all pixels
  double cpa = 0;   // class pixel accuracy of the class: TP / (TP + FP)  (precision; see docs)
  double mpa = 0;   // mean of the per-class pixel accuracies TP/(TP+FP) and TN/(TN+FN), present classes
  double iou = 0;   // TP / (TP + FP + FN)
  double miou = 0;  // mean of the class IoU and the background IoU TN / (TN + FN + FP), present classes
  bool class_present = true;       // the class occurs in the truth or the prediction (TP + FP + FN > 0)
  bool background_present = true;  // the background occurs in either (TN + FN + FP > 0)
};

// A class mask (255 = class) from a mask file's pixels: positive = 255 means pixels > 127 are
// the class; positive = 0 means pixels <= 127 are. Throws furrow::Error for other values.
cv::Mat class_mask(const cv::Mat& mask_pixels, int positive);

// Both CV_8U of one size, nonzero = class. Throws furrow::Error on a size or type mismatch.
Confusion confusion(const cv::Mat& predicted, const cv::Mat& truth);

// The metrics of one confusion, with the empty-class convention above. Throws furrow::Error for
// an empty confusion (no pixels) or negative counts.
Metrics metrics_from(const Confusion& c);

}  // namespace furrow::seg
