// The paper's metrics on hand-counted examples, and the empty-class convention (torchmetrics /
// scikit-learn: zero_division = 0, a class absent from truth and prediction left out of the means).
#include <gtest/gtest.h>

#include <cstring>

#include "core/seg/metrics.h"
#include "core/util/error.h"

namespace furrow::seg {
namespace {

// A mask from a string of '1' (class) and '0', row by row.
cv::Mat mask_from(const char* pixels, int cols) {
  const int n = static_cast<int>(std::strlen(pixels));
  cv::Mat m(n / cols, cols, CV_8U);
  for (int i = 0; i < n; ++i) m.at<uint8_t>(i / cols, i % cols) = pixels[i] == '1' ? 255 : 0;
  return m;
}

}  // namespace

TEST(Metrics, HandCountedExample) {
  // 4x4: truth has 5 class pixels, prediction 4; they share 3.
  cv::Mat truth = cv::Mat::zeros(4, 4, CV_8U), pred = cv::Mat::zeros(4, 4, CV_8U);
  truth.at<uint8_t>(0, 0) = truth.at<uint8_t>(0, 1) = truth.at<uint8_t>(0, 2) = 255;  // shared
  truth.at<uint8_t>(1, 0) = truth.at<uint8_t>(1, 1) = 255;                            // missed (FN)
  pred.at<uint8_t>(0, 0) = pred.at<uint8_t>(0, 1) = pred.at<uint8_t>(0, 2) = 255;
  pred.at<uint8_t>(3, 3) = 255;  // false alarm (FP)
  const Confusion c = confusion(pred, truth);
  EXPECT_EQ(c.tp, 3);
  EXPECT_EQ(c.fp, 1);
  EXPECT_EQ(c.fn, 2);
  EXPECT_EQ(c.tn, 10);
  const Metrics m = metrics_from(c);
  EXPECT_NEAR(m.pa, 13.0 / 16.0, 1e-12);
  EXPECT_NEAR(m.cpa, 3.0 / 4.0, 1e-12);
  EXPECT_NEAR(m.mpa, (3.0 / 4.0 + 10.0 / 12.0) / 2, 1e-12);
  EXPECT_NEAR(m.iou, 3.0 / 6.0, 1e-12);
  EXPECT_NEAR(m.miou, (3.0 / 6.0 + 10.0 / 13.0) / 2, 1e-12);
  EXPECT_TRUE(m.class_present);
  EXPECT_TRUE(m.background_present);
}

TEST(Metrics, PolarityOfMaskFiles) {
  cv::Mat file(2, 2, CV_8U, cv::Scalar(0));
  file.at<uint8_t>(0, 0) = 255;
  EXPECT_EQ(cv::countNonZero(class_mask(file, 255)), 1);
  EXPECT_EQ(cv::countNonZero(class_mask(file, 0)), 3);
  EXPECT_THROW(class_mask(file, 128), Error);
}

TEST(Metrics, ClassAbsentFromTruthAndPrediction) {
  // 3x3, no class pixel anywhere, predicted so. sklearn: jaccard_score(average='binary') = 0
  // (zero_division), jaccard_score(average='macro') = 1 (only label 0 is seen); torchmetrics'
  // MulticlassJaccardIndex(num_classes=2, average='macro') gives class 1 weight 0: 1.
  const cv::Mat none = mask_from("000000000", 3);
  const Metrics m = metrics_from(confusion(none, none));
  EXPECT_FALSE(m.class_present);
  EXPECT_TRUE(m.background_present);
  EXPECT_DOUBLE_EQ(m.pa, 1.0);
  EXPECT_DOUBLE_EQ(m.cpa, 0.0);
  EXPECT_DOUBLE_EQ(m.iou, 0.0);
  EXPECT_DOUBLE_EQ(m.mpa, 1.0);   // background only: 9 / 9
  EXPECT_DOUBLE_EQ(m.miou, 1.0);  // background only: 9 / 9
}

TEST(Metrics, ClassInTruthOnly) {
  // truth 1100, prediction 0000: TP 0, FP 0, FN 2, TN 2. The class is present (in the truth),
  // so it stays in the means with CPA 0/0 = 0 and IoU 0/2 = 0; background CPA 2/4, IoU 2/4.
  const Metrics m = metrics_from(confusion(mask_from("0000", 2), mask_from("1100", 2)));
  EXPECT_TRUE(m.class_present);
  EXPECT_DOUBLE_EQ(m.pa, 0.5);
  EXPECT_DOUBLE_EQ(m.cpa, 0.0);
  EXPECT_DOUBLE_EQ(m.iou, 0.0);
  EXPECT_DOUBLE_EQ(m.mpa, 0.25);   // (0 + 0.5) / 2, as sklearn precision_score(average='macro')
  EXPECT_DOUBLE_EQ(m.miou, 0.25);  // (0 + 0.5) / 2
}

TEST(Metrics, BackgroundAbsent) {
  // Everything is class, predicted so: TP 4. The background is left out of the means.
  const cv::Mat all = mask_from("1111", 2);
  const Metrics m = metrics_from(confusion(all, all));
  EXPECT_FALSE(m.background_present);
  EXPECT_DOUBLE_EQ(m.pa, 1.0);
  EXPECT_DOUBLE_EQ(m.cpa, 1.0);
  EXPECT_DOUBLE_EQ(m.iou, 1.0);
  EXPECT_DOUBLE_EQ(m.mpa, 1.0);
  EXPECT_DOUBLE_EQ(m.miou, 1.0);
}

TEST(Metrics, AllWrong) {
  // truth 000000, prediction 111000: TP 0, FP 3, FN 0, TN 3. CPA 0/3, IoU 0/3; background
  // CPA 3/3, IoU 3/6.
  const Metrics m = metrics_from(confusion(mask_from("111000", 3), mask_from("000000", 3)));
  EXPECT_TRUE(m.class_present);
  EXPECT_DOUBLE_EQ(m.pa, 0.5);
  EXPECT_DOUBLE_EQ(m.cpa, 0.0);
  EXPECT_DOUBLE_EQ(m.iou, 0.0);
  EXPECT_DOUBLE_EQ(m.mpa, 0.5);   // (0 + 1) / 2
  EXPECT_DOUBLE_EQ(m.miou, 0.25); // (0 + 0.5) / 2
}

TEST(Metrics, RefusesEmptyAndMismatched) {
  EXPECT_THROW(metrics_from(Confusion{}), Error);
  Confusion bad;
  bad.tp = -1;
  bad.tn = 3;
  EXPECT_THROW(metrics_from(bad), Error);
  EXPECT_THROW(confusion(cv::Mat::zeros(3, 3, CV_8U), cv::Mat::zeros(2, 3, CV_8U)), Error);
}

}  // namespace furrow::seg
