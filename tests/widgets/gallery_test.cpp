// Renders every widget with the app's font into PNGs under FURROW_TEST_OUTPUT_DIR/gallery_*.png,
// for looking at and for docs/widgets.md. Checks only that each picture is not blank.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/support/imgui_harness.h"
#include "widgets/image_view.h"
#include "widgets/plots.h"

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

}  // namespace
}  // namespace furrow::widgets
