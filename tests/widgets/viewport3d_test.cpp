// Viewport3D: points land where an independent pinhole projection of the camera puts them,
// and an orbit drag changes the picture.
#include "widgets/viewport3d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "tests/support/ui_harness.h"

namespace furrow::widgets {
namespace {

// Projects a world point with a look-at pinhole camera of vertical fov `fov_deg` into a w x h image.
cv::Point2d project(const ViewportCamera& c, cv::Vec3d X, int w, int h) {
  const cv::Vec3d f = cv::normalize(c.focal_point - c.position);
  const cv::Vec3d r = cv::normalize(f.cross(c.view_up));
  const cv::Vec3d u = r.cross(f);
  const cv::Vec3d d = X - c.position;
  const double fpx = (h / 2.0) / std::tan(c.vertical_fov_deg * CV_PI / 360.0);
  return {w / 2.0 + fpx * d.dot(r) / d.dot(f), h / 2.0 - fpx * d.dot(u) / d.dot(f)};
}

ViewportOptions flat_background() {
  ViewportOptions o;
  o.background_rgb = {0, 0, 0};
  o.background_top_rgb = {0, 0, 0};
  o.show_hint = false;
  return o;
}

TEST(Viewport3D, PointsAppearWhereTheyProject) {
  test::HarnessOptions ho;
  ho.width = 320;
  ho.height = 240;
  test::ImGuiHarness h(ho);
  Viewport3D view(flat_background());
  const std::vector<cv::Point3f> pts = {{0, 0, 0}, {1, 0.5f, 0}, {-1.2f, -0.6f, 0.3f}, {0.5f, -0.8f, -0.5f}};
  view.add_points(pts, {}, 7.0f, {1, 1, 1});
  ViewportCamera cam;
  cam.position = {0.3, 0.2, 6};
  cam.focal_point = {0, 0, 0};
  cam.view_up = {0, 1, 0};
  cam.vertical_fov_deg = 40;
  view.set_camera(cam);
  const auto body = [&] {
    test::begin_fullscreen_window("w");
    view.draw("3d", ImVec2(0, 0));
    ImGui::End();
  };
  h.frames(3, body);
  const cv::Mat img = h.read_bgr();
  h.save_png("viewport_points");
  ASSERT_EQ(view.image_max().x - view.image_min().x, 320);
  cv::Mat gray;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  for (const auto& p : pts) {
    const cv::Point2d q = project(view.camera(), cv::Vec3d(p.x, p.y, p.z), 320, 240);
    ASSERT_TRUE(q.x > 3 && q.y > 3 && q.x < 317 && q.y < 237) << q;
    EXPECT_GT(gray.at<uchar>(int(q.y), int(q.x)), 200) << "point " << p << " expected near " << q;
  }
  // Far from every point the background stays black.
  EXPECT_LT(gray.at<uchar>(10, 300), 20);
  // Exactly the points are lit: 4 squares of 7x7 px, allowing for edge rounding.
  const int lit = cv::countNonZero(gray > 100);
  EXPECT_GT(lit, 4 * 25);
  EXPECT_LT(lit, 4 * 81);
}

TEST(Viewport3D, OrbitDragChangesPictureAndCamera) {
  test::HarnessOptions ho;
  ho.width = 320;
  ho.height = 240;
  test::ImGuiHarness h(ho);
  Viewport3D view(flat_background());
  view.add_axes(cv::Matx44d::eye(), 1.0);
  view.add_board(cv::Matx44d::eye(), 0.8, 0.5);
  view.add_frustum(cv::Matx44d(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, -2, 0, 0, 0, 1), 60, 4.0 / 3.0, 0.5);
  const auto body = [&] {
    test::begin_fullscreen_window("w");
    view.draw("3d", ImVec2(0, 0));
    ImGui::End();
  };
  h.frames(3, body);
  const cv::Mat before = h.read_bgr();
  const auto renders_before = view.renders();
  h.frames(3, body);
  EXPECT_EQ(view.renders(), renders_before);  // nothing changed: no re-render
  const cv::Vec3d pos_before = view.camera().position;
  h.drag(ImVec2(160, 120), ImVec2(220, 140), body);
  const cv::Mat after = h.read_bgr();
  EXPECT_GT(cv::norm(view.camera().position - pos_before), 0.1);
  cv::Mat diff;
  cv::absdiff(before, after, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(diff > 30), 50);
  // Wheel zoom moves the camera towards the focal point.
  const ViewportCamera c0 = view.camera();
  h.mouse_move(ImVec2(160, 120));
  h.mouse_wheel(2);
  h.frame(body);
  const ViewportCamera c1 = view.camera();
  EXPECT_NEAR(cv::norm(c1.position - c1.focal_point), cv::norm(c0.position - c0.focal_point) / (1.15 * 1.15), 1e-6);
}

TEST(Viewport3D, TwoViewsInOneFrameKeepTheirOwnScenes) {
  test::HarnessOptions ho;
  ho.width = 320;
  ho.height = 160;
  test::ImGuiHarness h(ho);
  Viewport3D left(flat_background()), right(flat_background());
  ViewportCamera cam;
  cam.position = {0, 0, 5};
  left.set_camera(cam);
  right.set_camera(cam);
  left.add_points(std::vector<cv::Point3f>{{0, 0, 0}}, {}, 9.0f, {1, 0, 0});
  right.add_points(std::vector<cv::Point3f>{{0, 0, 0}}, {}, 9.0f, {0, 1, 0});
  const auto body = [&] {
    test::begin_fullscreen_window("w");
    left.draw("l", ImVec2(160, 160));
    ImGui::SameLine(0, 0);
    right.draw("r", ImVec2(160, 160));
    ImGui::End();
  };
  h.frames(3, body);
  const cv::Mat img = h.read_bgr();
  // Each view is 160x160 with the point at its centre (on the optical axis).
  EXPECT_TRUE(test::colour_near(img.at<cv::Vec3b>(80, 80), {0, 0, 255}, 10)) << img.at<cv::Vec3b>(80, 80);
  EXPECT_TRUE(test::colour_near(img.at<cv::Vec3b>(80, 240), {0, 255, 0}, 10)) << img.at<cv::Vec3b>(80, 240);
  EXPECT_TRUE(test::colour_near(img.at<cv::Vec3b>(20, 20), {0, 0, 0}, 10));
}

}  // namespace
}  // namespace furrow::widgets
