// Renders every widget with the app's font into PNGs under FURROW_TEST_OUTPUT_DIR/gallery_*.png,
// for looking at and for docs/widgets.md. Checks only that each picture is not blank.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/support/ui_harness.h"
#include "widgets/file_browser.h"
#include "widgets/image_view.h"
#include "widgets/job_progress.h"
#include "widgets/param_edit.h"
#include "widgets/plots.h"
#include "widgets/viewport3d.h"

namespace furrow::widgets {
namespace {

test::HarnessOptions gallery_options(int w, int h) {
  test::HarnessOptions o;
  o.width = w;
  o.height = h;
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (std::filesystem::exists(font)) o.font_path = font;
  return o;
}

void expect_not_blank(const cv::Mat& img) {
  cv::Mat gray;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(gray, mean, stddev);
  EXPECT_GT(stddev[0], 5.0);
}

TEST(Gallery, ImageViewWithOverlays) {
  test::ImGuiHarness h(gallery_options(900, 640));
  ImageView view;
  cv::Mat img = cv::imread("/usr/share/doc/opencv-doc/examples/data/left01.jpg", cv::IMREAD_COLOR);
  if (img.empty()) {
    img = cv::Mat(480, 640, CV_8UC3);
    cv::randu(img, 0, 255);
  }
  view.set_image(img);
  std::vector<cv::Point2f> corners;
  cv::findChessboardCorners(img, {9, 6}, corners);
  auto& c = view.layer("corners");
  for (auto& p : corners) c.add_point(p, 3.5f, IM_COL32(255, 210, 0, 255));
  if (!corners.empty()) {
    c.add_polyline(corners, IM_COL32(0, 200, 255, 200), 1.2f);
    c.add_label(corners[0] + cv::Point2f(6, 6), "origin");
  }
  auto& r = view.layer("residuals");
  for (size_t i = 0; i < corners.size(); i += 3)
    r.add_arrow(corners[i], corners[i] + cv::Point2f(std::sin(float(i)) * 0.6f, std::cos(float(i)) * 0.6f),
                IM_COL32(255, 80, 80, 255), 20.0f);
  cv::Mat mask = cv::Mat::zeros(img.size(), CV_8UC1);
  cv::circle(mask, {520, 380}, 70, 255, -1);
  view.set_mask(mask, IM_COL32(0, 255, 120, 255), 0.35f, "vegetation");
  const auto body = [&] {
    ImGui::SetNextWindowPos(ImVec2(10, 10));
    ImGui::SetNextWindowSize(ImVec2(880, 620));
    ImGui::Begin("left01.jpg", nullptr, ImGuiWindowFlags_NoSavedSettings);
    view.draw("view", ImVec2(0, 0));
    ImGui::End();
  };
  h.frames(3, body);
  h.mouse_move(ImVec2(300, 300));
  h.frames(2, body);
  h.save_png("gallery_image_view");
  expect_not_blank(h.read_bgr());
}

TEST(Gallery, Plots) {
  test::ImGuiHarness h(gallery_options(1000, 720));
  std::vector<double> counts(256);
  for (int i = 0; i < 256; ++i)
    counts[size_t(i)] = 900 * std::exp(-0.5 * std::pow((i - 70) / 18.0, 2)) + 500 * std::exp(-0.5 * std::pow((i - 180) / 25.0, 2));
  int threshold = 128;
  std::vector<double> errors = {0.31, 0.28, 0.45, 1.18, 0.35, 0.29, 0.41, 0.38, 0.33, 0.52, 0.30, 0.36, 0.27};
  std::vector<std::string> names;
  for (int i = 1; i <= 14; ++i)
    if (i != 10) names.push_back(std::to_string(i));
  std::vector<PlotSeries> conv(2);
  conv[0].name = "BP";
  conv[1].name = "GA-BP";
  for (int e = 0; e <= 200; ++e) {
    conv[0].x.push_back(e);
    conv[0].y.push_back(0.05 + 0.9 * std::exp(-e / 60.0));
    conv[1].x.push_back(e);
    conv[1].y.push_back(0.02 + 0.9 * std::exp(-e / 25.0));
  }
  std::vector<double> a, b;
  cv::RNG rng(3);
  for (int i = 0; i < 300; ++i) a.push_back(std::abs(rng.gaussian(0.4))), b.push_back(std::abs(rng.gaussian(0.25)));
  std::vector<PlotSeries> cdfs = {cdf_series("before", a), cdf_series("after", b)};
  cv::Mat coverage(6, 9, CV_32F);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c) coverage.at<float>(r, c) = float((r * 7 + c * 3) % 11);
  const auto body = [&] {
    ImGui::SetNextWindowPos(ImVec2(10, 10));
    ImGui::SetNextWindowSize(ImVec2(980, 700));
    ImGui::Begin("Plots", nullptr, ImGuiWindowFlags_NoSavedSettings);
    HistogramOptions ho;
    ho.title = "Excess-green index";
    ho.x_label = "index value (scaled to 0..255)";
    ho.shade_below = true;
    ImGui::BeginGroup();
    histogram("hist", counts, 0, 256, threshold, ImVec2(470, 200), ho);
    ImGui::EndGroup();
    ImGui::SameLine();
    BarChartOptions bo;
    bo.title = "Reprojection error per view";
    bo.x_label = "view";
    bo.y_label = "RMS [px]";
    bo.bar_labels = names;
    bo.threshold = 0.8;
    bo.threshold_label = "outlier cut 0.8 px";
    bo.selected = 3;
    bar_chart("bars", errors, ImVec2(470, 200), bo);
    LinePlotOptions lo;
    lo.title = "Training convergence";
    lo.x_label = "epoch";
    lo.y_label = "MSE";
    lo.log_y = true;
    line_plot("conv", conv, ImVec2(470, 220), lo);
    ImGui::SameLine();
    LinePlotOptions co;
    co.title = "Residual CDF";
    co.x_label = "error [px]";
    cdf_plot("cdf", cdfs, ImVec2(470, 220), co);
    HeatMapOptions hm;
    hm.title = "Board coverage (detections per cell)";
    hm.show_values = true;
    heat_map("heat", coverage, ImVec2(470, 220), hm);
    ImGui::End();
  };
  h.frames(3, body);
  h.mouse_move(ImVec2(300, 400));
  h.frames(2, body);
  h.save_png("gallery_plots");
  expect_not_blank(h.read_bgr());
}

cv::Matx44d pose(double yaw_deg, cv::Vec3d t) {
  // Camera looking along world +x with image y pointing to world -z, then yawed about world z.
  const double a = yaw_deg * CV_PI / 180, c = std::cos(a), s = std::sin(a);
  const cv::Matx33d yaw(c, -s, 0, s, c, 0, 0, 0, 1);
  const cv::Matx33d look(0, 0, 1, -1, 0, 0, 0, -1, 0);  // columns: camera x, y, z in world
  const cv::Matx33d R = yaw * look;
  return cv::Matx44d(R(0, 0), R(0, 1), R(0, 2), t[0], R(1, 0), R(1, 1), R(1, 2), t[1], R(2, 0), R(2, 1), R(2, 2), t[2],
                     0, 0, 0, 1);
}

TEST(Gallery, Viewport3D) {
  test::ImGuiHarness h(gallery_options(900, 600));
  Viewport3D view;
  view.add_ground_grid(10, 1);
  cv::RNG rng(5);
  std::vector<cv::Point3f> pts;
  std::vector<cv::Vec3b> cols;
  for (int i = 0; i < 6000; ++i) {  // a crop row: a ridge of points along x with plants on top
    const float x = float(rng.uniform(0.0, 8.0)), y = float(rng.gaussian(0.15) + (i % 3 - 1) * 0.75);
    const float z = float(std::max(0.0, 0.25 - std::abs(rng.gaussian(0.1))));
    pts.push_back({x, y, z});
    cols.push_back(z > 0.12f ? cv::Vec3b(60, uchar(160 + rng.uniform(0, 80)), 60) : cv::Vec3b(70, 90, 120));
  }
  view.add_points(pts, cols, 2.0f);
  view.add_axes(cv::Matx44d::eye(), 0.5);
  for (int k = 0; k < 3; ++k) {
    const cv::Matx44d T = pose(8.0 * (k - 1), {-0.5, 0.25 * (k - 1), 1.2});
    view.add_frustum(T, 70, 4.0 / 3.0, 0.45);
    view.add_axes(T, 0.2);
  }
  view.add_board(pose(0, {2.0, -0.4, 0.3}) * cv::Matx44d(0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1), 0.8, 0.55);
  ViewportCamera cam;
  cam.position = {-4, -5, 4};
  cam.focal_point = {2, 0, 0};
  cam.view_up = {0, 0, 1};
  cam.vertical_fov_deg = 35;
  view.set_camera(cam);
  const auto body = [&] {
    ImGui::SetNextWindowPos(ImVec2(10, 10));
    ImGui::SetNextWindowSize(ImVec2(880, 580));
    ImGui::Begin("Rig and point cloud", nullptr, ImGuiWindowFlags_NoSavedSettings);
    view.draw("3d", ImVec2(0, 0));
    ImGui::End();
  };
  h.frames(3, body);
  h.save_png("gallery_viewport3d");
  expect_not_blank(h.read_bgr());
}

TEST(Gallery, ControlsProgressAndBrowser) {
  test::ImGuiHarness h(gallery_options(1000, 460));
  struct {
    double threshold = 0.42;
    int kernel_px = 5;
    float min_area_px = 120.0f;
    bool invert = false;
    int method = 1;
    std::string name = "row-detector";
    double square_size_m = 0.025;
  } o;
  const std::array<const char*, 3> methods = {"Otsu", "Fixed", "Adaptive"};
  FileBrowser browser("/usr/share/doc/opencv-doc/examples/data", {{".jpg", ".png"}});
  std::string path = "/usr/share/doc/opencv-doc/examples/data/left01.jpg";
  const auto body = [&] {
    ImGui::SetNextWindowPos(ImVec2(10, 10));
    ImGui::SetNextWindowSize(ImVec2(420, 440));
    ImGui::Begin("Segmentation", nullptr, ImGuiWindowFlags_NoSavedSettings);
    param_section("Colour index");
    combo("Threshold method", o.method, methods, "How the cut on the index is chosen");
    slider("Threshold", o.threshold, 0.0, 1.0, "Cut on the normalised index: pixels above are vegetation");
    checkbox("Invert", o.invert, "Swap vegetation and soil");
    param_section("Clean-up");
    slider("Kernel [px]", o.kernel_px, 1, 15, "Morphological opening kernel size in pixels");
    slider("Min. area [px]", o.min_area_px, 1.0f, 10000.0f, "Blobs smaller than this are dropped", "%.0f", true);
    param_section("Board");
    input("Square size [m]", o.square_size_m, "Edge length of one chessboard square in metres", 0.001, "%.4f", 0.001, 1.0);
    text_input("Preset name", o.name, "Name under which the preset is saved");
    path_input("Images", path, browser, "Folder or first image of the capture set");
    ImGui::Spacing();
    ImGui::Separator();
    ImGui::Spacing();
    JobProgressView job;
    job.title = "Mono calibration (13 views)";
    job.fraction = 0.62;
    job.stage = "refining corners 8/13";
    job.elapsed_s = 3.4;
    job_progress("job1", job);
    ImGui::Spacing();
    JobProgressView job2;
    job2.title = "Loading point clouds";
    job2.fraction = -1;
    job2.stage = "reading frame_0042.pcd";
    job_progress("job2", job2);
    ImGui::End();
    ImGui::SetNextWindowPos(ImVec2(440, 10));
    ImGui::SetNextWindowSize(ImVec2(550, 440));
    ImGui::Begin("Open images", nullptr, ImGuiWindowFlags_NoSavedSettings);
    browser.draw("browser", ImVec2(0, 0));
    ImGui::End();
  };
  h.frames(3, body);
  h.mouse_move(ImVec2(150, 92));
  h.frames(3, body);
  h.save_png("gallery_controls");
  expect_not_blank(h.read_bgr());
}

}  // namespace
}  // namespace furrow::widgets
