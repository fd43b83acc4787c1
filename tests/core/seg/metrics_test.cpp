// The paper's metrics on a hand-counted example.
#include <gtest/gtest.h>

#include "core/seg/metrics.h"
#include "core/util/error.h"

namespace furrow::seg {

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
}

TEST(Metrics, PolarityOfMaskFiles) {
  cv::Mat file(2, 2, CV_8U, cv::Scalar(0));
  file.at<uint8_t>(0, 0) = 255;
  EXPECT_EQ(cv::countNonZero(class_mask(file, 255)), 1);
  EXPECT_EQ(cv::countNonZero(class_mask(file, 0)), 3);
  EXPECT_THROW(class_mask(file, 128), Error);
}

TEST(Metrics, PerfectAndEmpty) {
  cv::Mat a = cv::Mat::zeros(3, 3, CV_8U);
  const Metrics m = metrics_from(confusion(a, a));
  EXPECT_DOUBLE_EQ(m.pa, 1.0);
  EXPECT_DOUBLE_EQ(m.iou, 1.0);  // nothing to find, nothing found
  EXPECT_THROW(confusion(a, cv::Mat::zeros(2, 3, CV_8U)), Error);
}

}  // namespace furrow::seg
