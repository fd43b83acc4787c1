// The live per-frame analysis agrees with the separate calls it composes.
#include <gtest/gtest.h>

#include "core/seg/live.h"
#include "core/synth/farm_scene.h"

namespace furrow::seg {

TEST(Live, AnalyzeFrameComposesSegmentationLinesGroundAndMetrics) {
  synth::AisleOptions a;
  a.camera.width = 480;
  a.camera.height = 270;
  const synth::FarmImage img = synth::render_aisle(a, {0.10, 0, 1.0}, 12);
  FrameAnalysisOptions o;
  o.methods = {NavMethod::Triangle, NavMethod::LeastSquares, NavMethod::Hough};
  GroundCamera cam;
  cam.camera_matrix = a.camera.camera_matrix();
  o.camera = cam;
  const FrameAnalysis r = analyze_frame(img.image_bgr, o, img.mask);
  ASSERT_EQ(r.lines.size(), 3u);
  ASSERT_EQ(r.ground.size(), 3u);
  ASSERT_TRUE(r.metrics.has_value());
  EXPECT_GT(r.metrics->iou, 0.7);
  EXPECT_EQ(r.segmentation.index_image.size(), img.image_bgr.size());
  EXPECT_GE(r.segmentation.threshold, 0);
  EXPECT_EQ(r.lines[0].triangle.size(), 3u);
  ASSERT_TRUE(r.ground[0].valid);
  EXPECT_NEAR(r.ground[0].lateral_m, 0.10, 0.02);
  EXPECT_EQ(cv::countNonZero(r.segmentation.mask != segment_fast(img.image_bgr, SegmentOptions{}).mask), 0);
  EXPECT_FALSE(r.timings.empty());
}

}  // namespace furrow::seg
