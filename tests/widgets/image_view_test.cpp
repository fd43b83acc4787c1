// ImageView: pixels at 1:1 equal the input image, mask blending, upload caching, zoom/pan/click input.
#include "widgets/image_view.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "tests/support/ui_harness.h"

namespace furrow::widgets {
namespace {

using test::ImGuiHarness;

ImageViewOptions bare_options() {
  ImageViewOptions o;
  o.show_toolbar = false;
  o.show_inspector = false;
  return o;
}

struct Scene {
  ImageView view;
  ImageViewEvents last;
  bool clicked_once = false;
  cv::Point2d click_image;
  explicit Scene(ImageViewOptions o = bare_options()) : view(o) {}
  std::function<void()> body() {
    return [this] {
      test::begin_fullscreen_window("w");
      last = view.draw("view", ImVec2(0, 0));
      if (last.clicked) {
        clicked_once = true;
        click_image = last.click_image;
      }
      ImGui::End();
    };
  }
};

cv::Mat random_pattern(int w, int h, int type, uint64_t seed) {
  cv::Mat m(h, w, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

cv::Mat crop_image_region(const cv::Mat& frame, const ImageView& view, cv::Size size) {
  const ImVec2 p0 = view.image_to_screen({-0.5, -0.5});
  return frame(cv::Rect(int(std::lround(p0.x)), int(std::lround(p0.y)), size.width, size.height)).clone();
}

TEST(ImageView, OneToOneReproducesBgrPatternExactly) {
  ImGuiHarness h({320, 240});
  Scene s;
  const cv::Mat pattern = random_pattern(64, 48, CV_8UC3, 7);
  s.view.set_image(pattern);
  h.frames(2, s.body());
  s.view.set_scale(1.0);
  h.frames(2, s.body());
  ASSERT_DOUBLE_EQ(s.view.scale(), 1.0);
  const cv::Mat region = crop_image_region(h.read_bgr(), s.view, pattern.size());
  EXPECT_TRUE(test::images_match(region, pattern, "image_view_1to1_bgr"));
}

TEST(ImageView, OneToOneKeyReproducesGrayAndBgraPatterns) {
  ImGuiHarness h({320, 240});
  for (int type : {CV_8UC1, CV_8UC4}) {
    Scene s;
    cv::Mat pattern = random_pattern(50, 30, type, 11);
    if (type == CV_8UC4) pattern.forEach<cv::Vec4b>([](cv::Vec4b& p, const int*) { p[3] = 255; });
    s.view.set_image(pattern);
    h.frames(2, s.body());
    h.mouse_move(ImVec2(160, 120));
    h.type_char('1');
    h.frames(2, s.body());
    ASSERT_DOUBLE_EQ(s.view.scale(), 1.0);
    cv::Mat expected;
    cv::cvtColor(pattern, expected, type == CV_8UC1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
    EXPECT_TRUE(test::images_match(crop_image_region(h.read_bgr(), s.view, pattern.size()), expected,
                                   type == CV_8UC1 ? "image_view_1to1_gray" : "image_view_1to1_bgra"));
  }
}

TEST(ImageView, FloatImageMapsMinMaxToGray) {
  ImGuiHarness h({200, 200});
  Scene s;
  cv::Mat f(20, 40, CV_32FC1);
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) f.at<float>(r, c) = -1.0f + 3.0f * float(c) / float(f.cols - 1);  // -1 .. 2
  s.view.set_image(f, 0.0, 2.0);
  h.frames(2, s.body());
  s.view.set_scale(1.0);
  h.frames(2, s.body());
  cv::Mat expected(f.size(), CV_8UC3);
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) {
      const double v = std::clamp(double(f.at<float>(r, c)) / 2.0 * 255.0, 0.0, 255.0);
      expected.at<cv::Vec3b>(r, c) = cv::Vec3b::all(uchar(std::lround(v)));
    }
  test::CompareOptions tol;
  tol.channel_tolerance = 1;
  EXPECT_TRUE(test::images_match(crop_image_region(h.read_bgr(), s.view, f.size()), expected, "image_view_float", tol));
}

TEST(ImageView, MaskBlendsWithColourAndAlphaAndToggles) {
  ImGuiHarness h({200, 200});
  Scene s;
  const cv::Mat img(40, 40, CV_8UC3, cv::Scalar(100, 100, 100));
  cv::Mat mask = cv::Mat::zeros(40, 40, CV_8UC1);
  mask(cv::Rect(0, 0, 20, 40)).setTo(1);  // any non-zero value counts
  s.view.set_image(img);
  s.view.set_mask(mask, IM_COL32(255, 0, 0, 255), 0.4f);
  h.frames(2, s.body());
  s.view.set_scale(1.0);
  h.frames(2, s.body());
  const double a = std::lround(0.4 * 255) / 255.0;
  const cv::Vec3b blended(uchar(std::lround(100 * (1 - a))), uchar(std::lround(100 * (1 - a))),
                          uchar(std::lround(255 * a + 100 * (1 - a))));
  cv::Mat frame = h.read_bgr();
  cv::Mat region = crop_image_region(frame, s.view, img.size());
  cv::Mat expected(img.size(), CV_8UC3, cv::Scalar(100, 100, 100));
  expected(cv::Rect(0, 0, 20, 40)).setTo(cv::Scalar(blended[0], blended[1], blended[2]));
  test::CompareOptions tol;
  tol.channel_tolerance = 2;
  EXPECT_TRUE(test::images_match(region, expected, "image_view_mask", tol));
  s.view.set_mask_visible(false);
  h.frames(1, s.body());
  EXPECT_TRUE(test::images_match(crop_image_region(h.read_bgr(), s.view, img.size()), img, "image_view_mask_off", tol));
}

TEST(ImageView, UploadsOnlyWhenImageChanges) {
  ImGuiHarness h({200, 200});
  Scene s;
  s.view.set_image(random_pattern(30, 30, CV_8UC3, 1));
  h.frames(5, s.body());
  EXPECT_EQ(s.view.uploads(), 1u);
  const auto gen = s.view.generation();
  s.view.set_image(random_pattern(30, 30, CV_8UC3, 2));
  EXPECT_GT(s.view.generation(), gen);
  h.frames(3, s.body());
  EXPECT_EQ(s.view.uploads(), 2u);
}

TEST(ImageView, FitShowsWholeImageCentred) {
  ImGuiHarness h({300, 200});
  Scene s;
  s.view.set_image(random_pattern(60, 20, CV_8UC1, 3));
  h.frames(2, s.body());
  // Canvas is the whole 300x200 window: fit scale = min(300/60, 200/20) = 5, image 300x100 centred vertically.
  EXPECT_DOUBLE_EQ(s.view.scale(), 5.0);
  const ImVec2 p0 = s.view.image_to_screen({-0.5, -0.5});
  EXPECT_NEAR(p0.x, 0.0, 0.5);
  EXPECT_NEAR(p0.y, 50.0, 0.5);
  // Zoom away, then F restores the fit.
  h.mouse_move(ImVec2(100, 100));
  h.mouse_wheel(2);
  h.frame(s.body());
  EXPECT_NE(s.view.scale(), 5.0);
  h.type_char('f');
  h.frame(s.body());
  EXPECT_DOUBLE_EQ(s.view.scale(), 5.0);
}

TEST(ImageView, RefitsOnResizeUntilUserZooms) {
  ImGuiHarness h({300, 200});
  ImageView view(bare_options());
  view.set_image(random_pattern(60, 20, CV_8UC1, 3));
  ImVec2 size(300, 200);
  const auto body = [&] {
    test::begin_fullscreen_window("w");
    view.draw("view", size);
    ImGui::End();
  };
  h.frames(2, body);
  EXPECT_DOUBLE_EQ(view.scale(), 5.0);  // min(300/60, 200/20)
  size = ImVec2(120, 200);
  h.frame(body);
  EXPECT_DOUBLE_EQ(view.scale(), 2.0);  // min(120/60, 200/20)
  view.zoom_at(ImVec2(60, 100), 2.0);
  size = ImVec2(300, 200);
  h.frame(body);
  EXPECT_DOUBLE_EQ(view.scale(), 4.0);  // the user's zoom is kept
}

TEST(ImageView, ViewStateLocksTwoViews) {
  ImGuiHarness h({400, 200});
  ImageView a(bare_options()), b(bare_options());
  const cv::Mat img = random_pattern(64, 48, CV_8UC3, 9);
  a.set_image(img);
  b.set_image(img);
  const auto body = [&] {
    test::begin_fullscreen_window("w");
    a.draw("a", ImVec2(200, 200));
    ImGui::SameLine(0, 0);
    b.set_view_state(a.view_state());
    b.draw("b", ImVec2(200, 200));
    ImGui::End();
  };
  h.frames(2, body);
  h.mouse_move(ImVec2(70, 80));
  h.mouse_wheel(3);
  h.frame(body);
  h.frame(body);
  EXPECT_DOUBLE_EQ(b.scale(), a.scale());
  // The same image point sits at the same place relative to each canvas (within the pixel snap).
  const ImVec2 pa = a.image_to_screen({20, 30}), pb = b.image_to_screen({20, 30});
  EXPECT_NEAR(pb.x - b.canvas_min().x, pa.x - a.canvas_min().x, 1.0);
  EXPECT_NEAR(pb.y - b.canvas_min().y, pa.y - a.canvas_min().y, 1.0);
  const cv::Mat frame = h.read_bgr();
  EXPECT_TRUE(test::colour_near(test::pixel_at(frame, pa), test::pixel_at(frame, pb), 0));
}

TEST(ImageView, WheelZoomsByFactorAboutCursor) {
  ImGuiHarness h({320, 240});
  Scene s;
  s.view.set_image(random_pattern(64, 48, CV_8UC3, 4));
  h.frames(2, s.body());
  const double s0 = s.view.scale();
  const ImVec2 cursor(97, 131);
  const cv::Point2d before = s.view.screen_to_image(cursor);
  h.mouse_move(cursor);
  h.mouse_wheel(1);
  h.frame(s.body());
  EXPECT_NEAR(s.view.scale(), s0 * 1.2, 1e-9);
  cv::Point2d after = s.view.screen_to_image(cursor);
  // The drawn origin is snapped to whole screen pixels: at most half a screen pixel of drift.
  EXPECT_NEAR(after.x, before.x, 0.5 / s.view.scale() + 1e-6);
  EXPECT_NEAR(after.y, before.y, 0.5 / s.view.scale() + 1e-6);
  h.mouse_wheel(-3);
  h.frame(s.body());
  EXPECT_NEAR(s.view.scale(), s0 * 1.2 / (1.2 * 1.2 * 1.2), 1e-9);
  after = s.view.screen_to_image(cursor);
  EXPECT_NEAR(after.x, before.x, 0.5 / s.view.scale() + 1e-6);
  // Keyboard +/- use the same factor.
  h.type_char('+');
  h.frame(s.body());
  EXPECT_NEAR(s.view.scale(), s0 / 1.2, 1e-9);
}

TEST(ImageView, DragPansByMouseDelta) {
  ImGuiHarness h({320, 240});
  Scene s;
  s.view.set_image(random_pattern(64, 48, CV_8UC3, 5));
  h.frames(2, s.body());
  const ImVec2 before = s.view.image_to_screen({10, 10});
  h.drag(ImVec2(150, 120), ImVec2(190, 95), s.body());
  const ImVec2 after = s.view.image_to_screen({10, 10});
  EXPECT_NEAR(after.x - before.x, 40.0, 1.0);
  EXPECT_NEAR(after.y - before.y, -25.0, 1.0);
  EXPECT_FALSE(s.clicked_once);  // a drag is not a click
}

TEST(ImageView, ClickAndHoverReportImagePixel) {
  ImGuiHarness h({320, 240});
  Scene s;
  s.view.set_image(random_pattern(64, 48, CV_8UC3, 6));
  h.frames(2, s.body());
  const ImVec2 p = s.view.image_to_screen({12, 30});
  h.click(p, s.body());
  ASSERT_TRUE(s.clicked_once);
  EXPECT_NEAR(s.click_image.x, 12.0, 0.5);
  EXPECT_NEAR(s.click_image.y, 30.0, 0.5);
  EXPECT_TRUE(s.last.cursor_in_image);
  EXPECT_EQ(s.last.hovered_pixel, cv::Point(12, 30));
}

TEST(ImageView, OverlayLayersDrawAtImageCoordinatesAndToggle) {
  ImGuiHarness h({320, 240});
  Scene s;
  s.view.set_image(cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
  s.view.layer("corners").add_point({20, 20}, 4.0f, IM_COL32(255, 0, 0, 255));
  s.view.layer("region").add_polygon({{40, 5}, {60, 5}, {60, 25}, {40, 25}}, IM_COL32(0, 255, 0, 255),
                                     IM_COL32(0, 255, 0, 255));
  s.view.layer("residuals").add_arrow({5, 40}, {30, 40}, IM_COL32(0, 0, 255, 255), 2.0f, 3.0f);
  h.frames(3, s.body());
  cv::Mat frame = h.read_bgr();
  EXPECT_TRUE(test::colour_near(test::pixel_at(frame, s.view.image_to_screen({20, 20})), {0, 0, 255}, 10));
  EXPECT_TRUE(test::colour_near(test::pixel_at(frame, s.view.image_to_screen({50, 15})), {0, 255, 0}, 10));
  // length_scale 2 draws the residual from (5,40) to (55,40): its middle is at x = 30, beyond the raw end.
  EXPECT_TRUE(test::colour_near(test::pixel_at(frame, s.view.image_to_screen({40, 40})), {255, 0, 0}, 40));
  s.view.find_layer("corners")->visible = false;
  h.frame(s.body());
  frame = h.read_bgr();
  EXPECT_TRUE(test::colour_near(test::pixel_at(frame, s.view.image_to_screen({20, 20})), {0, 0, 0}, 10));
  EXPECT_TRUE(test::colour_near(test::pixel_at(frame, s.view.image_to_screen({50, 15})), {0, 255, 0}, 10));
}

TEST(ImageView, ToolbarCheckboxTogglesLayer) {
  ImGuiHarness h({400, 300});
  ImageViewOptions o;
  Scene s(o);
  s.view.set_image(cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
  s.view.layer("corners").add_point({20, 20}, 4.0f);
  h.frames(2, s.body());
  // The strip holds Fit, 1:1, zoom %, "|", then the layer's checkbox; its box is left of the label.
  // Find the checkbox by scanning the toolbar row for the checkbox frame colour would be brittle:
  // instead click at the label position computed from ImGui's own item layout of the same strip.
  ASSERT_TRUE(s.view.find_layer("corners")->visible);
  const float row_y = ImGui::GetFrameHeight() * 0.5f;
  bool toggled = false;
  for (float x = 120; x < 400 && !toggled; x += 6) {
    h.click(ImVec2(x, row_y), s.body());
    toggled = !s.view.find_layer("corners")->visible;
  }
  EXPECT_TRUE(toggled);
}

TEST(ImageView, RejectsUnsupportedTypes) {
  ImageView v;
  EXPECT_THROW(v.set_image(cv::Mat(4, 4, CV_32FC3)), furrow::Error);
}

}  // namespace
}  // namespace furrow::widgets
