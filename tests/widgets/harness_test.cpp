// The test harness itself: comparisons fail when they should and leave PNGs behind; frames render.
#include "tests/support/ui_harness.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace furrow::test {
namespace {

TEST(Harness, ImagesMatchHonoursToleranceAndWritesDiffOnFailure) {
  cv::Mat a(10, 10, CV_8UC3, cv::Scalar(10, 20, 30));
  cv::Mat b = a.clone();
  EXPECT_TRUE(images_match(a, b, "harness_same"));
  b.at<cv::Vec3b>(3, 4) = cv::Vec3b(13, 20, 30);
  EXPECT_FALSE(images_match(a, b, "harness_one_off"));
  CompareOptions loose;
  loose.channel_tolerance = 3;
  EXPECT_TRUE(images_match(a, b, "harness_tolerated", loose));
  loose.channel_tolerance = 0;
  loose.max_bad_fraction = 0.01;  // 1 of 100 pixels
  EXPECT_TRUE(images_match(a, b, "harness_fraction", loose));
  for (const char* suffix : {"_actual.png", "_expected.png", "_diff.png"})
    EXPECT_TRUE(std::filesystem::exists(output_dir() + "/harness_one_off" + suffix)) << suffix;
  EXPECT_FALSE(images_match(a, cv::Mat(5, 5, CV_8UC3), "harness_size"));
}

TEST(Harness, RendersClearColourAndWindows) {
  HarnessOptions o;
  o.width = 64;
  o.height = 48;
  o.clear_colour = ImVec4(1, 0, 0, 1);
  ImGuiHarness h(o);
  h.frames(2, [] {});
  cv::Mat img = h.read_bgr();
  ASSERT_EQ(img.size(), cv::Size(64, 48));
  EXPECT_EQ(img.at<cv::Vec3b>(20, 30), cv::Vec3b(0, 0, 255));
  h.frames(2, [] {
    begin_fullscreen_window("w");
    ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(10, 10), ImVec2(20, 20), IM_COL32(0, 255, 0, 255));
    ImGui::End();
  });
  img = h.read_bgr();
  EXPECT_EQ(img.at<cv::Vec3b>(15, 15), cv::Vec3b(0, 255, 0));
  // Outside the rectangle the (nearly opaque) window background covers the red clear colour.
  EXPECT_LT(img.at<cv::Vec3b>(5, 5)[2], 60);
}

}  // namespace
}  // namespace furrow::test
