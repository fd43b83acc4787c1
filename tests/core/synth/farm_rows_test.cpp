// Maize-row renderer: plants where the rows are, excess green separates them, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "core/seg/metrics.h"
#include "core/seg/segment.h"
#include "core/synth/farm_scene.h"

namespace furrow::synth {

TEST(FarmRows, PlantsSitOnTheRowsAndExgFindsThem) {
  RowsOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  const FarmImage img = render_rows(o, {0, 0, 0.3}, 2);
  const double share = cv::countNonZero(img.mask) / static_cast<double>(img.mask.total());
  EXPECT_GT(share, 0.03);
  EXPECT_LT(share, 0.5);
  // The image centre looks between the two rows (x = 0 on the floor): no plant there.
  EXPECT_EQ(cv::countNonZero(img.mask(cv::Rect(155, 170, 10, 10))), 0);
  seg::SegmentOptions s;
  s.factor = seg::parse_factor("2G-R-B");
  const seg::Metrics m = seg::metrics_from(seg::confusion(seg::segment_fast(img.image_bgr, s).mask, img.mask));
  EXPECT_GT(m.iou, 0.6);
  const FarmImage again = render_rows(o, {0, 0, 0.3}, 2);
  EXPECT_EQ(cv::countNonZero(img.image_bgr.reshape(1) != again.image_bgr.reshape(1)), 0);
}

}  // namespace furrow::synth
