// Plots: marker and bar geometry against the plot frame, dragging and clicking with simulated
// mouse input, CDF and tick helpers against hand-computed values, heat-map colours at the scale ends.
#include "widgets/plots.h"

#include <gtest/gtest.h>

#include <numeric>

#include "tests/support/ui_harness.h"

namespace furrow::widgets {
namespace {

using test::ImGuiHarness;

double mean(const std::vector<int>& v) { return v.empty() ? NAN : std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }

TEST(Histogram, MarkerSitsAtThresholdAndDragMovesIt) {
  ImGuiHarness h({400, 220});
  std::vector<double> counts(64);
  for (size_t i = 0; i < counts.size(); ++i) counts[i] = double(i % 16) + 1;
  int threshold = 100;
  bool changed_any = false;
  PlotFrame frame;
  HistogramOptions o;
  o.x_label = "gray level";
  o.frame_out = &frame;
  const auto body = [&] {
    test::begin_fullscreen_window("w", ImVec2(8, 8));
    changed_any |= histogram("hist", counts, 0.0, 256.0, threshold, ImVec2(0, 200), o);
    ImGui::End();
  };
  h.frames(2, body);
  ASSERT_FALSE(changed_any);
  // Expected marker x from the bin geometry: the plot spans x_min..x_max over the frame's width.
  auto expected_x = [&](double t) { return frame.min.x + (t - 0.0) / 256.0 * (frame.max.x - frame.min.x); };
  const int row = int((frame.min.y + frame.max.y) * 0.5f) + 20;  // below the value label
  const cv::Vec3b marker = test::to_bgr(o.marker_colour);
  cv::Mat img = h.read_bgr();
  auto cols = test::columns_with_colour(img, row, int(frame.min.x), int(frame.max.x), marker, 12);
  ASSERT_FALSE(cols.empty()) << h.save_png("histogram_marker_missing");
  EXPECT_LE(cols.size(), 3u);
  EXPECT_NEAR(mean(cols) + 0.5, expected_x(100), 1.5);

  // Drag the marker to where 180 is; the bound int follows and the picture changes.
  h.drag(ImVec2(float(expected_x(100)), float(row)), ImVec2(float(expected_x(180)), float(row)), body, 5);
  EXPECT_TRUE(changed_any);
  EXPECT_NEAR(threshold, 180, 1);
  img = h.read_bgr();
  cols = test::columns_with_colour(img, row, int(frame.min.x), int(frame.max.x), marker, 12);
  ASSERT_FALSE(cols.empty());
  EXPECT_NEAR(mean(cols) + 0.5, expected_x(threshold), 1.5);
  EXPECT_GT(std::abs(mean(cols) - expected_x(100)), 50);
}

TEST(Histogram, BarHeightsFollowCounts) {
  ImGuiHarness h({400, 220});
  std::vector<double> counts = {1, 2, 4, 8};
  double threshold = 0.0;
  PlotFrame frame;
  HistogramOptions o;
  o.frame_out = &frame;
  const auto body = [&] {
    test::begin_fullscreen_window("w", ImVec2(8, 8));
    histogram("hist", counts, 0.0, 4.0, threshold, ImVec2(0, 200), o);
    ImGui::End();
  };
  h.frames(2, body);
  cv::Mat img = h.read_bgr();
  const cv::Vec3b bar = test::to_bgr(o.bar_colour);
  for (int i = 1; i < 4; ++i) {
    const int x = int(frame.x_to_screen(i + 0.5));
    // Top of bar i: first bar-coloured pixel scanning down the column; expected from the y mapping.
    int top = -1;
    for (int y = int(frame.min.y); y < int(frame.max.y); ++y)
      if (test::colour_near(img.at<cv::Vec3b>(y, x), bar, 6)) {
        top = y;
        break;
      }
    const double expected_top = frame.max.y - counts[size_t(i)] / frame.y_max * (frame.max.y - frame.min.y);
    EXPECT_NEAR(top, expected_top, 1.5) << "bin " << i;
  }
}

TEST(BarChart, ClickingBarReturnsItsIndexAndSelectionHighlights) {
  ImGuiHarness h({500, 240});
  const std::vector<double> values = {0.3, 0.5, 0.2, 0.9, 0.4, 0.35, 0.6, 0.25};
  int clicked = -1, selected = -1;
  PlotFrame frame;
  BarChartOptions o;
  o.frame_out = &frame;
  o.threshold = 0.55;
  o.threshold_label = "outlier cut";
  const auto body = [&] {
    test::begin_fullscreen_window("w", ImVec2(8, 8));
    o.selected = selected;
    const int k = bar_chart("bars", values, ImVec2(0, 220), o);
    if (k >= 0) clicked = k, selected = k;
    ImGui::End();
  };
  h.frames(2, body);
  for (int k : {6, 1}) {
    clicked = -1;
    // Bar k spans x in [k, k+1): click at its centre, a little above the axis.
    h.click(ImVec2(frame.x_to_screen(k + 0.5), frame.max.y - 3), body);
    EXPECT_EQ(clicked, k);
  }
  h.mouse_move(ImVec2(2, 2));  // hover nowhere so no hover tint
  h.frames(2, body);
  cv::Mat img = h.read_bgr();
  EXPECT_TRUE(test::colour_near(test::pixel_at(img, ImVec2(frame.x_to_screen(1.5), frame.max.y - 3)),
                                test::to_bgr(o.selected_colour), 6));
  // Bars above the cut use the warning colour, bars below the normal one.
  EXPECT_TRUE(test::colour_near(test::pixel_at(img, ImVec2(frame.x_to_screen(3.5), frame.max.y - 3)),
                                test::to_bgr(o.above_colour), 6));
  EXPECT_TRUE(test::colour_near(test::pixel_at(img, ImVec2(frame.x_to_screen(2.5), frame.max.y - 3)),
                                test::to_bgr(o.bar_colour), 6));
  // The threshold line crosses the plot at y(0.55), including between bars.
  const float ty = std::round(frame.y_to_screen(0.55));
  EXPECT_TRUE(test::colour_near(test::pixel_at(img, ImVec2(frame.x_to_screen(0.02), ty)),
                                test::to_bgr(o.threshold_colour), 10));
  // Clicking outside every bar returns -1.
  clicked = -1;
  h.click(ImVec2(frame.max.x + 4, frame.max.y - 3), body);
  EXPECT_EQ(clicked, -1);
}

TEST(LinePlot, SeriesPassThroughMappedPoints) {
  ImGuiHarness h({420, 260});
  std::vector<PlotSeries> series(2);
  series[0].name = "BP";
  series[0].x = {0, 10};
  series[0].y = {0.25, 0.25};
  series[0].thickness_px = 3;
  series[1].name = "GA-BP";
  series[1].x = {0, 10};
  series[1].y = {0.0, 1.0};
  series[1].thickness_px = 3;
  PlotFrame frame;
  LinePlotOptions o;
  o.x_label = "epoch";
  o.y_label = "loss";
  o.y_min = 0;
  o.y_max = 1;
  o.hover_readout = false;
  o.frame_out = &frame;
  const auto body = [&] {
    test::begin_fullscreen_window("w", ImVec2(8, 8));
    line_plot("lines", series, ImVec2(0, 240), o);
    ImGui::End();
  };
  h.frames(2, body);
  cv::Mat img = h.read_bgr();
  EXPECT_DOUBLE_EQ(frame.x_min, 0);
  EXPECT_DOUBLE_EQ(frame.x_max, 10);
  const ImVec2 on_flat(frame.min.x + (frame.max.x - frame.min.x) * 0.2f, frame.max.y - 0.25f * (frame.max.y - frame.min.y));
  EXPECT_TRUE(test::colour_near(test::pixel_at(img, on_flat), test::to_bgr(series_colour(0)), 40));
  const ImVec2 on_diag(frame.min.x + (frame.max.x - frame.min.x) * 0.6f, frame.max.y - 0.6f * (frame.max.y - frame.min.y));
  EXPECT_TRUE(test::colour_near(test::pixel_at(img, on_diag), test::to_bgr(series_colour(1)), 40));
}

TEST(Plots, CdfSeriesIsSortedFractions) {
  const PlotSeries s = cdf_series("err", {3.0, 1.0, NAN, 2.0, 2.0});
  EXPECT_EQ(s.x, (std::vector<double>{1, 2, 2, 3}));
  EXPECT_EQ(s.y, (std::vector<double>{0.25, 0.5, 0.75, 1.0}));
  EXPECT_TRUE(s.step);
}

TEST(Plots, NiceTicksUseOneTwoFiveSteps) {
  const auto t = nice_ticks(0.0, 1.0, 5);
  ASSERT_EQ(t.size(), 6u);
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], 0.2 * double(i), 1e-12);
  EXPECT_EQ(nice_ticks(3, 97, 5), (std::vector<double>{20, 40, 60, 80}));
  EXPECT_TRUE(nice_ticks(1, 1).empty());
}

TEST(HeatMap, EndsOfScaleAreViridisEndsAndHoverReportsCell) {
  ImGuiHarness h({400, 260});
  cv::Mat grid = (cv::Mat_<int>(2, 3) << 0, 1, 2, 3, 4, 5);
  PlotFrame frame;
  HeatMapOptions o;
  o.frame_out = &frame;
  cv::Point hovered{-1, -1};
  const auto body = [&] {
    test::begin_fullscreen_window("w", ImVec2(8, 8));
    hovered = heat_map("heat", grid, ImVec2(0, 240), o);
    ImGui::End();
  };
  h.frames(2, body);
  cv::Mat img = h.read_bgr();
  const float cw = (frame.max.x - frame.min.x) / 3, ch = (frame.max.y - frame.min.y) / 2;
  // Published viridis end points: #440154 (low) and #FDE725 (high).
  EXPECT_TRUE(test::colour_near(test::pixel_at(img, ImVec2(frame.min.x + cw * 0.5f, frame.min.y + ch * 0.5f)),
                                cv::Vec3b(0x54, 0x01, 0x44), 2));
  EXPECT_TRUE(test::colour_near(test::pixel_at(img, ImVec2(frame.min.x + cw * 2.5f, frame.min.y + ch * 1.5f)),
                                cv::Vec3b(0x25, 0xE7, 0xFD), 2));
  h.mouse_move(ImVec2(frame.min.x + cw * 1.5f, frame.min.y + ch * 1.5f));
  h.frame(body);
  EXPECT_EQ(hovered, cv::Point(1, 1));
}

}  // namespace
}  // namespace furrow::widgets
