// Job progress: the bar fills to the fraction and the Cancel button reports a click.
#include "widgets/job_progress.h"

#include <gtest/gtest.h>

#include "tests/support/ui_harness.h"

namespace furrow::widgets {
namespace {

TEST(JobProgress, BarFillsToFractionAndCancelClickReturnsTrue) {
  test::ImGuiHarness h({400, 120});
  int cancels = 0;
  ImVec2 group_min, group_max;
  JobProgressView job;
  job.title = "Mono calibration";
  job.fraction = 0.25;
  job.stage = "detecting corners 3/13";
  job.elapsed_s = 4.2;
  const auto body = [&] {
    test::begin_fullscreen_window("w", ImVec2(8, 8));
    cancels += job_progress("job", job, 384);
    group_min = ImGui::GetItemRectMin();
    group_max = ImGui::GetItemRectMax();
    ImGui::End();
  };
  h.frames(2, body);
  EXPECT_NEAR(group_max.x - group_min.x, 384, 1);
  const float line = ImGui::GetTextLineHeightWithSpacing();
  const float bar_y = group_min.y + line + ImGui::GetFrameHeight() * 0.5f;
  const cv::Mat img = h.read_bgr();
  const cv::Vec3b fill = test::to_bgr(ImGui::GetColorU32(ImGuiCol_CheckMark));
  // The bar starts at the group's left edge; 25% filled means x = 10% of the group is filled, 60% is not.
  EXPECT_TRUE(test::colour_near(test::pixel_at(img, ImVec2(group_min.x + 0.10f * 384, bar_y)), fill, 8));
  EXPECT_FALSE(test::colour_near(test::pixel_at(img, ImVec2(group_min.x + 0.60f * 384, bar_y)), fill, 8));
  // Cancel sits at the right end of the bar row.
  h.click(ImVec2(group_max.x - 10, bar_y), body);
  EXPECT_EQ(cancels, 1);
  // Without cancellable there is no button there.
  job.cancellable = false;
  h.click(ImVec2(group_max.x - 10, bar_y), body);
  EXPECT_EQ(cancels, 1);
}

}  // namespace
}  // namespace furrow::widgets
