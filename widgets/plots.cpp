// Plot implementations: one shared axes/frame layout, then each plot kind on top of it.
#include "widgets/plots.h"

#include <algorithm>
#include <array>
#include <cstdio>

namespace furrow::widgets {

namespace {

constexpr float kTickLen = 4.0f;
constexpr float kPad = 6.0f;

ImU32 style_colour(ImGuiCol c, float alpha_mul = 1.0f) {
  ImVec4 v = ImGui::GetStyleColorVec4(c);
  v.w *= alpha_mul;
  return ImGui::ColorConvertFloat4ToU32(v);
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

struct Axes {
  ImVec2 outer_min, outer_max;
  PlotFrame frame;
  bool log_y = false;
};

// Lays out title, y label (above the axis, left), tick labels and x label (below, centred);
// draws background, grid, axes and ticks. Returns the frame for data mapping.
Axes layout_axes(ImVec2 outer_min, ImVec2 size, const char* title, const char* x_label, const char* y_label,
                 double x_min, double x_max, double y_min, double y_max, const char* x_format, const char* y_format,
                 bool log_y = false, bool x_ticks = true, float right_margin = 10.0f, bool x_label_row = true) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float line_h = ImGui::GetTextLineHeight();
  Axes a;
  a.outer_min = outer_min;
  a.outer_max = ImVec2(outer_min.x + size.x, outer_min.y + size.y);
  a.log_y = log_y;
  if (!(x_max > x_min)) x_max = x_min + 1;
  if (!(y_max > y_min)) y_max = y_min + 1;
  std::vector<double> yt;
  if (log_y) {  // whole decades only: 0.316 is not a tick anyone reads
    const bool few_decades = y_max - y_min < 2.5;
    for (double e = std::floor(y_min); e <= y_max; e += 1)
      for (double m : {1.0, 2.0, 5.0}) {
        const double t = e + std::log10(m);
        if ((m == 1.0 || few_decades) && t >= y_min && t <= y_max) yt.push_back(t);
      }
  } else {
    yt = nice_ticks(y_min, y_max, std::max(2, int(size.y / 40)));
  }
  float label_w = 0;
  for (double t : yt) {
    const std::string s = log_y ? fmt("%g", std::pow(10.0, t)) : fmt(y_format, t);
    label_w = std::max(label_w, ImGui::CalcTextSize(s.c_str()).x);
  }
  const bool top_row = title || y_label;
  const float top = top_row ? line_h + kPad : kPad;
  const float bottom = (x_ticks || x_label_row ? line_h + kTickLen + 2 : kPad) + (x_label ? line_h + 2 : 0) + 2;
  const float left = label_w + kTickLen + kPad + 2;
  PlotFrame& f = a.frame;
  f.min = ImVec2(std::floor(outer_min.x + left), std::floor(outer_min.y + top));
  f.max = ImVec2(std::floor(a.outer_max.x - right_margin), std::floor(a.outer_max.y - bottom));
  if (f.max.x < f.min.x + 10) f.max.x = f.min.x + 10;
  if (f.max.y < f.min.y + 10) f.max.y = f.min.y + 10;
  f.x_min = x_min;
  f.x_max = x_max;
  f.y_min = y_min;
  f.y_max = y_max;

  const ImU32 text = style_colour(ImGuiCol_Text);
  const ImU32 dim = style_colour(ImGuiCol_TextDisabled);
  const ImU32 grid = style_colour(ImGuiCol_Border, 0.45f);
  const ImU32 axis = style_colour(ImGuiCol_TextDisabled, 0.9f);
  dl->AddRectFilled(f.min, f.max, style_colour(ImGuiCol_FrameBg, 0.6f));
  if (y_label) dl->AddText(ImVec2(outer_min.x + 2, outer_min.y), dim, y_label);
  if (title) {
    const float tw = ImGui::CalcTextSize(title).x;
    dl->AddText(ImVec2(std::max(f.min.x, (f.min.x + f.max.x - tw) * 0.5f), outer_min.y), text, title);
  }
  for (double t : yt) {
    const float y = std::round(f.y_to_screen(t)) + 0.5f;
    if (y < f.min.y - 0.5f || y > f.max.y + 0.5f) continue;
    dl->AddLine(ImVec2(f.min.x, y), ImVec2(f.max.x, y), grid);
    dl->AddLine(ImVec2(f.min.x - kTickLen, y), ImVec2(f.min.x, y), axis);
    const std::string s = log_y ? fmt("%g", std::pow(10.0, t)) : fmt(y_format, t);
    const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
    dl->AddText(ImVec2(f.min.x - kTickLen - 3 - ts.x, y - ts.y * 0.5f), dim, s.c_str());
  }
  if (x_ticks) {
    const int target = std::max(2, int((f.max.x - f.min.x) / 70));
    for (double t : nice_ticks(x_min, x_max, target)) {
      const float x = std::round(f.x_to_screen(t)) + 0.5f;
      if (x < f.min.x - 0.5f || x > f.max.x + 0.5f) continue;
      dl->AddLine(ImVec2(x, f.min.y), ImVec2(x, f.max.y), grid);
      dl->AddLine(ImVec2(x, f.max.y), ImVec2(x, f.max.y + kTickLen), axis);
      const std::string s = fmt(x_format, t);
      const float tw = ImGui::CalcTextSize(s.c_str()).x;
      dl->AddText(ImVec2(x - tw * 0.5f, f.max.y + kTickLen + 1), dim, s.c_str());
    }
  }
  if (x_label) {
    const float tw = ImGui::CalcTextSize(x_label).x;
    dl->AddText(ImVec2((f.min.x + f.max.x - tw) * 0.5f, a.outer_max.y - line_h - 1), dim, x_label);
  }
  dl->AddLine(ImVec2(f.min.x - 0.5f, f.max.y + 0.5f), ImVec2(f.max.x, f.max.y + 0.5f), axis);
  dl->AddLine(ImVec2(f.min.x - 0.5f, f.min.y), ImVec2(f.min.x - 0.5f, f.max.y + 0.5f), axis);
  return a;
}

ImVec2 resolve_size(ImVec2 size, float default_h) {
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  return ImVec2(size.x > 0 ? size.x : std::max(avail.x, 50.0f), size.y > 0 ? size.y : default_h);
}

template <typename T>
bool histogram_impl(const char* id, std::span<const double> counts, double x_min, double x_max, T& threshold,
                    ImVec2 size_in, const HistogramOptions& o) {
  ImGui::PushID(id);
  const ImVec2 size = resolve_size(size_in, 160);
  const ImVec2 pos = ImGui::GetCursorScreenPos();
  double peak = 0;
  for (double c : counts) peak = std::max(peak, o.log_counts ? std::log10(1 + c) : c);
  if (peak <= 0) peak = 1;
  const Axes a = layout_axes(pos, size, o.title, o.x_label, o.y_label, x_min, x_max, 0, peak * 1.08, "%g",
                             o.log_counts ? "%.1f" : "%g");
  const PlotFrame& f = a.frame;
  if (o.frame_out) *o.frame_out = f;
  ImDrawList* dl = ImGui::GetWindowDrawList();

  ImGui::SetCursorScreenPos(f.min);
  ImGui::InvisibleButton("plot", ImVec2(f.max.x - f.min.x, f.max.y - f.min.y));
  bool changed = false;
  if (ImGui::IsItemActive()) {
    double v = std::clamp(f.screen_to_x(ImGui::GetIO().MousePos.x), x_min, x_max);
    T nv = std::is_integral_v<T> ? T(std::lround(v)) : T(v);
    if (nv != threshold) {
      threshold = nv;
      changed = true;
    }
  }
  const bool hovered = ImGui::IsItemHovered();

  dl->PushClipRect(f.min, f.max, true);
  const double n = double(counts.size());
  const double w = (x_max - x_min) / std::max(1.0, n);
  const double t = double(threshold);
  for (size_t i = 0; i < counts.size(); ++i) {
    const double c = o.log_counts ? std::log10(1 + counts[i]) : counts[i];
    if (c <= 0) continue;
    const double b0 = x_min + double(i) * w;
    const float x0 = f.x_to_screen(b0), x1 = f.x_to_screen(b0 + w);
    ImU32 col = o.bar_colour;
    if (o.shade_below && b0 + w <= t) col = (col & ~IM_COL32_A_MASK) | (IM_COL32_A_MASK & IM_COL32(0, 0, 0, 110));
    dl->AddRectFilled(ImVec2(x0, f.y_to_screen(c)), ImVec2(std::max(x1, x0 + 1), f.max.y), col);
  }
  dl->PopClipRect();
  // Marker: a 2-pixel band left of the rounded screen x, a handle and the value.
  const float mx = std::round(f.x_to_screen(t));
  dl->AddRectFilled(ImVec2(mx - 1, f.min.y), ImVec2(mx + 1, f.max.y), o.marker_colour);
  dl->AddTriangleFilled(ImVec2(mx - 6, f.min.y - 1), ImVec2(mx + 6, f.min.y - 1), ImVec2(mx, f.min.y + 7),
                        o.marker_colour);
  const std::string label = std::is_integral_v<T> ? fmt("%.0f", t) : fmt("%.3g", t);
  const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
  float lx = mx + 5;
  if (lx + ts.x > f.max.x) lx = mx - 5 - ts.x;
  dl->AddRectFilled(ImVec2(lx - 2, f.min.y + 8), ImVec2(lx + ts.x + 2, f.min.y + 8 + ts.y), IM_COL32(0, 0, 0, 140),
                    2);
  dl->AddText(ImVec2(lx, f.min.y + 8), o.marker_colour, label.c_str());
  if (hovered && !ImGui::IsItemActive()) {
    const double x = f.screen_to_x(ImGui::GetIO().MousePos.x);
    const long bin = long(std::floor((x - x_min) / w));
    if (bin >= 0 && bin < long(counts.size()))
      ImGui::SetTooltip("[%g, %g): %g\nclick or drag to move the threshold", x_min + double(bin) * w,
                        x_min + double(bin + 1) * w, counts[size_t(bin)]);
  }
  ImGui::SetCursorScreenPos(pos);
  ImGui::Dummy(size);
  ImGui::PopID();
  return changed;
}

}  // namespace

ImU32 series_colour(int index) {
  static constexpr std::array<ImU32, 8> kPalette = {
      IM_COL32(86, 156, 214, 255), IM_COL32(255, 159, 64, 255), IM_COL32(92, 200, 120, 255),
      IM_COL32(231, 96, 96, 255),  IM_COL32(180, 130, 220, 255), IM_COL32(240, 210, 80, 255),
      IM_COL32(100, 200, 220, 255), IM_COL32(220, 130, 180, 255)};
  return kPalette[size_t(std::abs(index)) % kPalette.size()];
}

ImU32 colour_scale(double t) {
  static constexpr std::array<std::array<float, 3>, 9> kViridis = {{{68, 1, 84},
                                                                     {71, 44, 122},
                                                                     {59, 81, 139},
                                                                     {44, 113, 142},
                                                                     {33, 144, 141},
                                                                     {39, 173, 129},
                                                                     {92, 200, 99},
                                                                     {170, 220, 50},
                                                                     {253, 231, 37}}};
  if (!(t >= 0)) t = 0;  // NaN too
  if (t > 1) t = 1;
  const double s = t * 8.0;
  const int i = std::min(7, int(s));
  const float u = float(s - i);
  const auto& a = kViridis[size_t(i)];
  const auto& b = kViridis[size_t(i + 1)];
  return IM_COL32(int(a[0] + (b[0] - a[0]) * u + 0.5f), int(a[1] + (b[1] - a[1]) * u + 0.5f),
                  int(a[2] + (b[2] - a[2]) * u + 0.5f), 255);
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first; k * step <= hi + step * 1e-9; k += 1) ticks.push_back(std::abs(k) < 1e-12 ? 0.0 : k * step);
  return ticks;
}

bool histogram(const char* id, std::span<const double> counts, double x_min, double x_max, double& threshold,
               ImVec2 size, const HistogramOptions& options) {
  return histogram_impl(id, counts, x_min, x_max, threshold, size, options);
}

bool histogram(const char* id, std::span<const double> counts, double x_min, double x_max, int& threshold,
               ImVec2 size, const HistogramOptions& options) {
  return histogram_impl(id, counts, x_min, x_max, threshold, size, options);
}

int bar_chart(const char* id, std::span<const double> values, ImVec2 size_in, const BarChartOptions& o) {
  ImGui::PushID(id);
  const ImVec2 size = resolve_size(size_in, 160);
  const ImVec2 pos = ImGui::GetCursorScreenPos();
  double peak = 0;
  for (double v : values) peak = std::max(peak, v);
  if (std::isfinite(o.threshold)) peak = std::max(peak, o.threshold);
  if (peak <= 0) peak = 1;
  const double n = std::max<double>(1, double(values.size()));
  // The x axis is categorical: draw our own per-bar labels instead of numeric ticks.
  const Axes a = layout_axes(pos, size, o.title, o.x_label, o.y_label, 0, n, 0, peak * 1.1, "%g", "%g", false,
                             false, 10.0f);
  const PlotFrame& f = a.frame;
  if (o.frame_out) *o.frame_out = f;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  ImGui::SetCursorScreenPos(f.min);
  const bool pressed = ImGui::InvisibleButton("plot", ImVec2(f.max.x - f.min.x, f.max.y - f.min.y));
  const bool hovered = ImGui::IsItemHovered();
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  int under = -1;
  if (hovered || pressed) {
    const double x = f.screen_to_x(mouse.x);
    if (x >= 0 && x < n) under = int(x);
  }
  const float bar_w = (f.max.x - f.min.x) / float(n);
  const float gap = bar_w >= 5 ? std::max(1.0f, bar_w * 0.18f) : 0.0f;
  const ImU32 dim = style_colour(ImGuiCol_TextDisabled);
  float last_label_end = -1e9f;
  for (size_t i = 0; i < values.size(); ++i) {
    const float x0 = f.x_to_screen(double(i)) + gap * 0.5f, x1 = f.x_to_screen(double(i + 1)) - gap * 0.5f;
    ImU32 col = o.bar_colour;
    if (std::isfinite(o.threshold) && values[i] > o.threshold) col = o.above_colour;
    if (int(i) == o.selected) col = o.selected_colour;
    if (int(i) == under) col = (col & ~IM_COL32_A_MASK) | IM_COL32(0, 0, 0, 200);
    const float top = f.y_to_screen(std::max(0.0, values[i]));
    dl->AddRectFilled(ImVec2(x0, top), ImVec2(std::max(x1, x0 + 1), f.max.y), col);
    if (int(i) == o.selected) dl->AddRect(ImVec2(x0 - 1, top - 1), ImVec2(x1 + 1, f.max.y), style_colour(ImGuiCol_Text));
    // Category labels, skipping those that would overlap their neighbour.
    const std::string label = i < o.bar_labels.size() ? o.bar_labels[i] : std::to_string(i);
    const float tw = ImGui::CalcTextSize(label.c_str()).x;
    const float cx = (x0 + x1) * 0.5f;
    if (cx - tw * 0.5f > last_label_end + 4) {
      dl->AddText(ImVec2(cx - tw * 0.5f, f.max.y + 3), dim, label.c_str());
      last_label_end = cx + tw * 0.5f;
    }
  }
  if (std::isfinite(o.threshold)) {
    const float y = std::round(f.y_to_screen(o.threshold));
    dl->AddRectFilled(ImVec2(f.min.x, y - 1), ImVec2(f.max.x, y + 1), o.threshold_colour);
    if (o.threshold_label) {
      const ImVec2 ts = ImGui::CalcTextSize(o.threshold_label);
      dl->AddText(ImVec2(f.max.x - ts.x - 4, y - ts.y - 2), o.threshold_colour, o.threshold_label);
    }
  }
  if (hovered && under >= 0 && size_t(under) < values.size()) {
    const std::string label = size_t(under) < o.bar_labels.size() ? o.bar_labels[size_t(under)] : std::to_string(under);
    ImGui::SetTooltip("%s: %s", label.c_str(), fmt(o.value_format, values[size_t(under)]).c_str());
  }
  ImGui::SetCursorScreenPos(pos);
  ImGui::Dummy(size);
  ImGui::PopID();
  return pressed && under >= 0 && size_t(under) < values.size() ? under : -1;
}

PlotSeries cdf_series(std::string name, std::vector<double> values, ImU32 colour) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  std::sort(values.begin(), values.end());
  PlotSeries s;
  s.name = std::move(name);
  s.colour = colour;
  s.step = true;
  s.x = values;
  s.y.resize(values.size());
  for (size_t i = 0; i < values.size(); ++i) s.y[i] = double(i + 1) / double(values.size());
  return s;
}

bool line_plot(const char* id, std::span<const PlotSeries> series, ImVec2 size_in, const LinePlotOptions& o,
               double* hovered_x) {
  ImGui::PushID(id);
  const ImVec2 size = resolve_size(size_in, 200);
  const ImVec2 pos = ImGui::GetCursorScreenPos();
  auto xs = [](const PlotSeries& s, size_t i) { return s.x.empty() ? double(i) : s.x[i]; };
  auto ty = [&](double y) { return o.log_y ? (y > 0 ? std::log10(y) : NAN) : y; };
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series)
    for (size_t i = 0; i < s.y.size(); ++i) {
      const double x = xs(s, i), y = ty(s.y[i]);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (o.include_zero && !o.log_y && y0 > 0) y0 = 0;
  if (y1 > y0) {
    const double pad = (y1 - y0) * 0.05;
    y1 += pad;
    if (!(o.include_zero && y0 == 0)) y0 -= pad;
  }
  if (std::isfinite(o.x_min)) x0 = o.x_min;
  if (std::isfinite(o.x_max)) x1 = o.x_max;
  if (std::isfinite(o.y_min)) y0 = ty(o.y_min);
  if (std::isfinite(o.y_max)) y1 = ty(o.y_max);
  const Axes a = layout_axes(pos, size, o.title, o.x_label, o.y_label, x0, x1, y0, y1, o.x_format, o.y_format,
                             o.log_y);
  const PlotFrame& f = a.frame;
  if (o.frame_out) *o.frame_out = f;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  ImGui::SetCursorScreenPos(f.min);
  ImGui::InvisibleButton("plot", ImVec2(f.max.x - f.min.x, f.max.y - f.min.y));
  const bool hovered = ImGui::IsItemHovered();

  dl->PushClipRect(f.min, f.max, true);
  if (std::isfinite(o.marker_x)) {
    const float x = std::round(f.x_to_screen(o.marker_x)) + 0.5f;
    dl->AddLine(ImVec2(x, f.min.y), ImVec2(x, f.max.y), style_colour(ImGuiCol_Text, 0.5f), 1.0f);
  }
  std::vector<ImVec2> pts;
  for (size_t si = 0; si < series.size(); ++si) {
    const PlotSeries& s = series[si];
    const ImU32 col = s.colour ? s.colour : series_colour(int(si));
    pts.clear();
    auto flush = [&] {
      if (pts.size() >= 2) dl->AddPolyline(pts.data(), int(pts.size()), col, 0, s.thickness_px);
      pts.clear();
    };
    if (s.step && !s.y.empty()) pts.push_back(ImVec2(f.x_to_screen(xs(s, 0)), f.y_to_screen(o.log_y ? y0 : 0.0)));
    for (size_t i = 0; i < s.y.size(); ++i) {
      const double x = xs(s, i), y = ty(s.y[i]);
      if (!std::isfinite(x) || !std::isfinite(y)) {
        flush();
        continue;
      }
      const ImVec2 p(f.x_to_screen(x), f.y_to_screen(y));
      if (s.step && !pts.empty()) pts.push_back(ImVec2(p.x, pts.back().y));
      pts.push_back(p);
      if (s.markers) dl->AddCircleFilled(p, s.thickness_px + 1.5f, col, 10);
    }
    if (s.step && !pts.empty()) pts.push_back(ImVec2(f.max.x, pts.back().y));
    flush();
  }
  double hx = NAN;
  if (hovered && o.hover_readout) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    hx = f.screen_to_x(m.x);
    dl->AddLine(ImVec2(m.x, f.min.y), ImVec2(m.x, f.max.y), style_colour(ImGuiCol_Text, 0.35f));
    std::string tip = "x " + fmt(o.x_format, hx);
    for (size_t si = 0; si < series.size(); ++si) {
      const PlotSeries& s = series[si];
      size_t best = s.y.size();
      double best_d = INFINITY;
      for (size_t i = 0; i < s.y.size(); ++i) {
        const double d = std::abs(xs(s, i) - hx);
        if (d < best_d) best_d = d, best = i;
      }
      if (best < s.y.size()) {
        tip += "\n" + (s.name.empty() ? std::string("series ") + std::to_string(si) : s.name) + ": " +
               fmt(o.y_format, s.y[best]);
        dl->AddCircle(ImVec2(f.x_to_screen(xs(s, best)), f.y_to_screen(ty(s.y[best]))), 4.0f,
                      s.colour ? s.colour : series_colour(int(si)), 12, 1.5f);
      }
    }
    ImGui::SetTooltip("%s", tip.c_str());
  }
  dl->PopClipRect();
  if (o.legend) {
    float w = 0;
    int rows = 0;
    for (const auto& s : series)
      if (!s.name.empty()) w = std::max(w, ImGui::CalcTextSize(s.name.c_str()).x), ++rows;
    if (rows > 0) {
      const float lh = ImGui::GetTextLineHeight() + 2;
      const ImVec2 b0(f.max.x - w - 34, f.min.y + 6), b1(f.max.x - 6, f.min.y + 6 + rows * lh + 6);
      dl->AddRectFilled(b0, b1, style_colour(ImGuiCol_PopupBg, 0.85f), 3);
      dl->AddRect(b0, b1, style_colour(ImGuiCol_Border), 3);
      float y = b0.y + 4;
      for (size_t si = 0; si < series.size(); ++si) {
        if (series[si].name.empty()) continue;
        const ImU32 col = series[si].colour ? series[si].colour : series_colour(int(si));
        dl->AddLine(ImVec2(b0.x + 6, y + lh * 0.5f), ImVec2(b0.x + 20, y + lh * 0.5f), col, 2.5f);
        dl->AddText(ImVec2(b0.x + 26, y), style_colour(ImGuiCol_Text), series[si].name.c_str());
        y += lh;
      }
    }
  }
  if (hovered_x) *hovered_x = hx;
  ImGui::SetCursorScreenPos(pos);
  ImGui::Dummy(size);
  ImGui::PopID();
  return hovered;
}

bool cdf_plot(const char* id, std::span<const PlotSeries> cdfs, ImVec2 size, LinePlotOptions options) {
  options.y_min = 0;
  options.y_max = 1.02;
  if (!options.y_label) options.y_label = "fraction";
  if (std::string(options.y_format) == "%g") options.y_format = "%.1f";
  return line_plot(id, cdfs, size, options);
}

cv::Point heat_map(const char* id, const cv::Mat& grid_in, ImVec2 size_in, const HeatMapOptions& o) {
  ImGui::PushID(id);
  const ImVec2 size = resolve_size(size_in, 200);
  const ImVec2 pos = ImGui::GetCursorScreenPos();
  cv::Mat grid;
  if (!grid_in.empty()) grid_in.reshape(1).convertTo(grid, CV_64F);
  double lo = o.min_value, hi = o.max_value;
  if (!grid.empty() && (!std::isfinite(lo) || !std::isfinite(hi))) {
    double mn = 0, mx = 0;
    cv::minMaxLoc(grid, &mn, &mx, nullptr, nullptr, grid == grid);
    if (!std::isfinite(lo)) lo = mn;
    if (!std::isfinite(hi)) hi = mx;
  }
  if (!(hi > lo)) hi = lo + 1;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float line_h = ImGui::GetTextLineHeight();
  const float top = o.title ? line_h + kPad : 0;
  float bar_space = 0;
  std::vector<double> ticks;
  if (o.colour_bar) {
    ticks = nice_ticks(lo, hi, std::max(2, int(size.y / 45)));
    float tw = 0;
    for (double t : ticks) tw = std::max(tw, ImGui::CalcTextSize(fmt("%g", t).c_str()).x);
    bar_space = 14 + 12 + kTickLen + tw + 4;
  }
  cv::Point hovered{-1, -1};
  const int rows = grid.rows, cols = grid.cols;
  // Square-ish cells when they fit, centred in the available width.
  const float avail_w = size.x - bar_space, avail_h = size.y - top;
  PlotFrame f;
  if (rows > 0 && cols > 0) {
    const float cell = std::floor(std::min(avail_w / float(cols), avail_h / float(rows)));
    const float cw = std::max(1.0f, cell), gw = cw * float(cols), gh = cw * float(rows);
    f.min = ImVec2(std::floor(pos.x), std::floor(pos.y + top));
    f.max = ImVec2(f.min.x + gw, f.min.y + gh);
  } else {
    f.min = ImVec2(pos.x, pos.y + top);
    f.max = ImVec2(pos.x + avail_w, pos.y + size.y);
  }
  f.x_min = 0;
  f.x_max = std::max(1, cols);
  f.y_min = std::max(1, rows);
  f.y_max = 0;
  if (o.frame_out) *o.frame_out = f;
  if (o.title) {
    const float tw = ImGui::CalcTextSize(o.title).x;
    dl->AddText(ImVec2((f.min.x + f.max.x - tw) * 0.5f, pos.y), style_colour(ImGuiCol_Text), o.title);
  }
  ImGui::SetCursorScreenPos(f.min);
  ImGui::InvisibleButton("grid", ImVec2(std::max(1.0f, f.max.x - f.min.x), std::max(1.0f, f.max.y - f.min.y)));
  if (ImGui::IsItemHovered() && rows > 0) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int c = int((m.x - f.min.x) / (f.max.x - f.min.x) * cols), r = int((m.y - f.min.y) / (f.max.y - f.min.y) * rows);
    if (c >= 0 && c < cols && r >= 0 && r < rows) {
      hovered = {c, r};
      ImGui::SetTooltip("row %d, column %d: %s", r, c, fmt("%g", grid.at<double>(r, c)).c_str());
    }
  }
  const float cw = rows > 0 ? (f.max.x - f.min.x) / float(cols) : 0, ch = rows > 0 ? (f.max.y - f.min.y) / float(rows) : 0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double v = grid.at<double>(r, c);
      const ImVec2 p0(f.min.x + c * cw, f.min.y + r * ch), p1(p0.x + cw, p0.y + ch);
      const ImU32 col = std::isfinite(v) ? colour_scale((v - lo) / (hi - lo)) : style_colour(ImGuiCol_FrameBg);
      dl->AddRectFilled(p0, p1, col);
      if (o.show_values && std::isfinite(v)) {
        const std::string s = fmt(o.value_format, v);
        const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
        if (ts.x + 4 < cw && ts.y + 2 < ch) {
          const ImVec4 cv4 = ImGui::ColorConvertU32ToFloat4(col);
          const float lum = 0.299f * cv4.x + 0.587f * cv4.y + 0.114f * cv4.z;
          dl->AddText(ImVec2(p0.x + (cw - ts.x) * 0.5f, p0.y + (ch - ts.y) * 0.5f),
                      lum > 0.55f ? IM_COL32(0, 0, 0, 255) : IM_COL32(255, 255, 255, 255), s.c_str());
        }
      }
    }
  if (hovered.x >= 0)
    dl->AddRect(ImVec2(f.min.x + hovered.x * cw, f.min.y + hovered.y * ch),
                ImVec2(f.min.x + (hovered.x + 1) * cw, f.min.y + (hovered.y + 1) * ch), IM_COL32(255, 255, 255, 255), 0,
                0, 2.0f);
  if (o.colour_bar) {
    const float bx0 = f.max.x + 14, bx1 = bx0 + 12;
    const float by0 = f.min.y, by1 = std::max(f.max.y, by0 + 20);
    const int steps = 64;
    for (int i = 0; i < steps; ++i) {
      const float y0 = by1 - (by1 - by0) * float(i + 1) / steps, y1 = by1 - (by1 - by0) * float(i) / steps;
      dl->AddRectFilled(ImVec2(bx0, std::floor(y0)), ImVec2(bx1, std::ceil(y1)), colour_scale((i + 0.5) / steps));
    }
    dl->AddRect(ImVec2(bx0 - 0.5f, by0 - 0.5f), ImVec2(bx1 + 0.5f, by1 + 0.5f), style_colour(ImGuiCol_Border));
    for (double t : ticks) {
      const float y = std::round(by1 - float((t - lo) / (hi - lo)) * (by1 - by0)) + 0.5f;
      dl->AddLine(ImVec2(bx1, y), ImVec2(bx1 + kTickLen, y), style_colour(ImGuiCol_TextDisabled));
      const std::string s = fmt("%g", t);
      dl->AddText(ImVec2(bx1 + kTickLen + 3, y - line_h * 0.5f), style_colour(ImGuiCol_TextDisabled), s.c_str());
    }
  }
  ImGui::SetCursorScreenPos(pos);
  ImGui::Dummy(size);
  ImGui::PopID();
  return hovered;
}

}  // namespace furrow::widgets
