// Plots drawn with ImDrawList (Debian has no ImPlot): histogram with a draggable threshold marker,
// bar chart with clickable bars and a threshold line, line/CDF plots with axes, ticks, labels and
// legend, and a heat map of a small grid with a colour scale. Each call is immediate-mode:
// pass the data every frame; the functions keep no state of their own.
// Threading: UI thread only.
#pragma once
#include <imgui.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

namespace furrow::widgets {

// The plot area of the last plot drawn and its data ranges: maps data <-> screen coordinates.
struct PlotFrame {
  ImVec2 min{0, 0}, max{0, 0};   // plot area (inside the axes) in screen coordinates
  double x_min = 0, x_max = 1;    // data range shown along x (left..right)
  double y_min = 0, y_max = 1;    // data range shown along y (bottom..top)
  float x_to_screen(double x) const { return float(min.x + (x - x_min) / (x_max - x_min) * (max.x - min.x)); }
  float y_to_screen(double y) const { return float(max.y - (y - y_min) / (y_max - y_min) * (max.y - min.y)); }
  double screen_to_x(float sx) const { return x_min + (sx - min.x) / (max.x - min.x) * (x_max - x_min); }
  double screen_to_y(float sy) const { return y_min + (max.y - sy) / (max.y - min.y) * (y_max - y_min); }
};

// Standard colours for series, in order; readable on dark and light themes.
ImU32 series_colour(int index);

struct HistogramOptions {
  const char* title = nullptr;     // drawn above the plot; nullptr = none
  const char* x_label = nullptr;   // axis labels; nullptr = none
  const char* y_label = "count";
  ImU32 bar_colour = IM_COL32(90, 140, 200, 255);
  ImU32 marker_colour = IM_COL32(255, 170, 40, 255);  // threshold marker line and handle
  bool shade_below = false;  // tint bins left of the threshold (e.g. "background")
  bool log_counts = false;   // y axis as log10(1 + count)
  PlotFrame* frame_out = nullptr;  // receives the plot geometry (panels, tests)
};

// counts[i] is the number of samples in [x_min + i*w, x_min + (i+1)*w), w = (x_max - x_min)/counts.size().
// The marker sits at x = threshold; click or drag in the plot moves it. Returns true when threshold changed.
bool histogram(const char* id, std::span<const double> counts, double x_min, double x_max, double& threshold,
               ImVec2 size, const HistogramOptions& options = {});
// Integer threshold (e.g. 0..255 gray levels): the dragged value is rounded to the nearest integer.
bool histogram(const char* id, std::span<const double> counts, double x_min, double x_max, int& threshold,
               ImVec2 size, const HistogramOptions& options = {});

struct BarChartOptions {
  const char* title = nullptr;
  const char* x_label = nullptr;
  const char* y_label = nullptr;
  std::span<const std::string> bar_labels;  // optional tick label per bar (shown when they fit); else the index
  int selected = -1;                        // bar drawn highlighted
  double threshold = std::numeric_limits<double>::quiet_NaN();  // horizontal line (e.g. outlier cut); NaN = none
  const char* threshold_label = nullptr;    // text at the line's right end
  ImU32 bar_colour = IM_COL32(90, 140, 200, 255);
  ImU32 above_colour = IM_COL32(220, 90, 80, 255);     // bars above the threshold
  ImU32 selected_colour = IM_COL32(255, 200, 60, 255);
  ImU32 threshold_colour = IM_COL32(230, 80, 70, 255);
  const char* value_format = "%.3f";  // tooltip value format
  PlotFrame* frame_out = nullptr;
};

// Bar i spans x in [i, i+1) of the frame. Returns the index of the bar clicked this frame, or -1.
int bar_chart(const char* id, std::span<const double> values, ImVec2 size, const BarChartOptions& options = {});

struct PlotSeries {
  std::string name;       // legend entry; empty = not in the legend
  std::vector<double> x;  // same length as y; empty x = 0, 1, 2, ...
  std::vector<double> y;
  ImU32 colour = 0;       // 0 = series_colour(index)
  float thickness_px = 1.8f;
  bool markers = false;   // small dots at the samples
  bool step = false;      // staircase (CDFs): horizontal then vertical
};

struct LinePlotOptions {
  const char* title = nullptr;
  const char* x_label = nullptr;
  const char* y_label = nullptr;
  double x_min = NAN, x_max = NAN, y_min = NAN, y_max = NAN;  // NaN = from the data (y includes 0 if include_zero)
  bool include_zero = true;     // auto y range starts at 0 for non-negative data
  bool log_y = false;           // log10 y axis (values <= 0 skipped)
  bool legend = true;
  bool hover_readout = true;    // vertical guide and nearest values in a tooltip
  const char* x_format = "%g";  // tick/readout formats
  const char* y_format = "%g";
  double marker_x = NAN;        // vertical reference line (e.g. current frame); NaN = none
  PlotFrame* frame_out = nullptr;
};

// Returns true when the plot is hovered; hovered_x (optional) receives the data x under the cursor.
bool line_plot(const char* id, std::span<const PlotSeries> series, ImVec2 size, const LinePlotOptions& options = {},
               double* hovered_x = nullptr);

// Empirical CDF of `values` as a step series (x sorted values, y = fraction <= x) for line_plot().
PlotSeries cdf_series(std::string name, std::vector<double> values, ImU32 colour = 0);
// Convenience: line_plot of the CDFs with y in [0, 1] and y label "fraction".
bool cdf_plot(const char* id, std::span<const PlotSeries> cdfs, ImVec2 size, LinePlotOptions options = {});

struct HeatMapOptions {
  const char* title = nullptr;
  double min_value = NAN, max_value = NAN;  // colour scale range; NaN = from the data
  bool show_values = false;                 // print each cell's value when cells are large enough
  const char* value_format = "%.0f";
  bool colour_bar = true;                   // scale on the right
  PlotFrame* frame_out = nullptr;           // x = column, y = row (row 0 at the top: y_min = rows, y_max = 0)
};

// grid: 1-channel numeric cv::Mat (any depth). Returns the hovered cell or (-1, -1).
cv::Point heat_map(const char* id, const cv::Mat& grid, ImVec2 size, const HeatMapOptions& options = {});

// Viridis-like colour for t in [0, 1] (perceptually ordered, colour-blind safe).
ImU32 colour_scale(double t);

// "Nice" tick positions (1, 2, 5 x 10^k) covering [lo, hi] with about `target` ticks.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace furrow::widgets
