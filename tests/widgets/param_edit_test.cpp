// Parameter editors: mouse input on the real controls changes the bound fields and the picture.
#include "widgets/param_edit.h"

#include <gtest/gtest.h>

#include <array>
#include <opencv2/core.hpp>

#include "tests/support/ui_harness.h"

namespace furrow::widgets {
namespace {

struct Options {
  double threshold = 0.2;   // a double slider
  int kernel_px = 3;        // an int slider
  bool invert = false;      // a checkbox
  int method = 0;           // a combo index
  enum class Mode { Fast, Accurate, Exhaustive } mode = Mode::Fast;
};

constexpr std::array<const char*, 3> kMethods = {"Otsu", "Fixed", "Adaptive"};
constexpr std::array<const char*, 3> kModes = {"fast", "accurate", "exhaustive"};

struct Rects {
  ImVec2 min[5], max[5];
};

struct Panel {
  Options o;
  Rects r;
  int changes = 0;
  std::function<void()> body() {
    return [this] {
      test::begin_fullscreen_window("w", ImVec2(8, 8));
      changes += slider("Threshold", o.threshold, 0.0, 1.0, "Cut on the index value", "%.3f");
      r.min[0] = ImGui::GetItemRectMin(), r.max[0] = ImGui::GetItemRectMax();
      changes += slider("Kernel", o.kernel_px, 1, 15, "Morphology kernel size in pixels");
      r.min[1] = ImGui::GetItemRectMin(), r.max[1] = ImGui::GetItemRectMax();
      changes += checkbox("Invert", o.invert, "Swap foreground and background");
      r.min[2] = ImGui::GetItemRectMin(), r.max[2] = ImGui::GetItemRectMax();
      changes += combo("Method", o.method, kMethods, "How the threshold is chosen");
      r.min[3] = ImGui::GetItemRectMin(), r.max[3] = ImGui::GetItemRectMax();
      changes += combo("Mode", o.mode, kModes, "Speed/accuracy trade-off");
      r.min[4] = ImGui::GetItemRectMin(), r.max[4] = ImGui::GetItemRectMax();
      ImGui::End();
    };
  }
};

ImVec2 centre(ImVec2 a, ImVec2 b) { return ImVec2((a.x + b.x) * 0.5f, (a.y + b.y) * 0.5f); }

TEST(ParamEdit, SliderDragChangesBoundFieldAndPicture) {
  test::ImGuiHarness h({480, 260});
  Panel p;
  h.frames(2, p.body());
  const cv::Mat before = h.read_bgr();
  const ImVec2 a = p.r.min[0], b = p.r.max[0];
  ASSERT_GT(b.x - a.x, 100);
  const float y = (a.y + b.y) * 0.5f;
  const float to_x = a.x + 0.8f * (b.x - a.x);
  h.drag(ImVec2(a.x + 0.3f * (b.x - a.x), y), ImVec2(to_x, y), p.body());
  // The grab maps the control's width (less its small grab and padding) linearly onto [0, 1].
  EXPECT_NEAR(p.o.threshold, 0.8, 0.04);
  EXPECT_GT(p.changes, 0);
  const cv::Mat after = h.read_bgr();
  const cv::Rect slider_rect(int(a.x), int(a.y), int(b.x - a.x), int(b.y - a.y));
  EXPECT_GT(cv::norm(before(slider_rect), after(slider_rect), cv::NORM_L1), 1000.0);

  // Integer slider dragged past its right end clamps to the maximum.
  h.drag(centre(p.r.min[1], p.r.max[1]), ImVec2(p.r.max[1].x + 50, centre(p.r.min[1], p.r.max[1]).y), p.body());
  EXPECT_EQ(p.o.kernel_px, 15);
}

TEST(ParamEdit, CheckboxClickToggles) {
  test::ImGuiHarness h({480, 260});
  Panel p;
  h.frames(2, p.body());
  h.click(centre(p.r.min[2], p.r.max[2]), p.body());
  EXPECT_TRUE(p.o.invert);
  EXPECT_EQ(p.changes, 1);
  h.click(centre(p.r.min[2], p.r.max[2]), p.body());
  EXPECT_FALSE(p.o.invert);
}

TEST(ParamEdit, ComboPicksClickedEntry) {
  test::ImGuiHarness h({480, 300});
  Panel p;
  h.frames(2, p.body());
  for (int which : {3, 4}) {
    h.click(centre(p.r.min[which], p.r.max[which]), p.body());
    h.frames(2, p.body());  // the popup appears
    // Entries are listed below the combo, one text line (plus item spacing) each, after the popup's padding.
    const ImGuiStyle& st = ImGui::GetStyle();
    const float pitch = ImGui::GetTextLineHeightWithSpacing();
    const float y = p.r.max[which].y + st.WindowPadding.y + 2 * pitch + ImGui::GetTextLineHeight() * 0.5f;
    h.click(ImVec2(p.r.min[which].x + 30, y), p.body());
    h.frame(p.body());
  }
  EXPECT_EQ(p.o.method, 2);
  EXPECT_EQ(p.o.mode, Options::Mode::Exhaustive);
}

TEST(ParamEdit, HoverShowsTooltip) {
  test::ImGuiHarness h({480, 260});
  Panel p;
  h.frames(2, p.body());
  const cv::Mat before = h.read_bgr();
  h.mouse_move(centre(p.r.min[1], p.r.max[1]));
  h.frames(3, p.body());
  const cv::Mat after = h.read_bgr();
  // Only the tooltip (below/right of the cursor) adds pixels; the Kernel slider itself is unchanged.
  const cv::Rect below(0, int(p.r.max[1].y) + 4, 480, 260 - int(p.r.max[1].y) - 4);
  EXPECT_GT(cv::norm(before(below), after(below), cv::NORM_L1), 2000.0);
  EXPECT_EQ(p.changes, 0);
}

}  // namespace
}  // namespace furrow::widgets
