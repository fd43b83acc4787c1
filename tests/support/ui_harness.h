// Headless ImGui test harness: an EGL context, an ImGui context with the OpenGL3 backend,
// frame stepping with scripted mouse/keyboard input (ImGui 1.86 API) and pixel read-back,
// plus an image comparison that writes actual/expected/diff PNGs when it fails.
// Shared by the widget tests and the app panel tests (library furrow_test_support).
#pragma once
#include <gtest/gtest.h>
#include <imgui.h>

#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace furrow::widgets {
class EglContext;
}

namespace furrow::test {

struct HarnessOptions {
  int width = 640;   // framebuffer width in pixels (also io.DisplaySize.x)
  int height = 480;  // framebuffer height in pixels
  bool dark_theme = true;               // ImGui::StyleColorsDark, else StyleColorsLight
  std::string font_path;                // TTF to load; empty = ImGui's built-in font (deterministic)
  float font_size_px = 15.0f;           // size for font_path
  ImVec4 clear_colour{0.1f, 0.1f, 0.1f, 1.0f};  // framebuffer clear colour before each frame
};

// One harness per test; not thread-safe (GL and ImGui live on the creating thread).
class ImGuiHarness {
 public:
  explicit ImGuiHarness(const HarnessOptions& options = {});
  ~ImGuiHarness();
  ImGuiHarness(const ImGuiHarness&) = delete;
  ImGuiHarness& operator=(const ImGuiHarness&) = delete;

  // Runs one frame: applies the pending input, NewFrame, body(), Render, draws into the FBO.
  // Mouse wheel and typed characters are consumed by that frame; buttons/keys stay held.
  void frame(const std::function<void()>& body);
  // Runs n frames with the same body (windows need 2 frames to appear in ImGui 1.86).
  void frames(int n, const std::function<void()>& body);
  // The last rendered frame as 8-bit BGR, top row first.
  cv::Mat read_bgr() const;
  // Saves read_bgr() to FURROW_TEST_OUTPUT_DIR/<name>.png and returns the path (for looking at).
  std::string save_png(const std::string& name) const;

  ImGuiIO& io();
  int width() const { return options_.width; }
  int height() const { return options_.height; }

  // Input for the next frame(s).
  void mouse_move(ImVec2 screen_pos);
  void mouse_button(int button, bool down);
  void mouse_wheel(float notches);
  void type_char(unsigned int c);
  void key(ImGuiKey key, bool down);  // one of ImGuiKey_* (mapped through io.KeyMap)

  // Lets `seconds` of simulated time pass in one frame (double-click windows, animations).
  void wait(double seconds, const std::function<void()>& body);
  // Convenience: press at from, move in `steps` frames to to, release, running `body` each frame.
  void drag(ImVec2 from, ImVec2 to, const std::function<void()>& body, int steps = 4, int button = 0);
  // Convenience: move to p, press, release (three frames).
  void click(ImVec2 p, const std::function<void()>& body, int button = 0);

 private:
  HarnessOptions options_;
  std::unique_ptr<widgets::EglContext> gl_;
  ImGuiContext* imgui_ = nullptr;
};

// Begins a borderless window covering the whole display with no padding, so a widget drawn in
// it starts at screen (0,0) + `padding`. Pair with ImGui::End().
void begin_fullscreen_window(const char* name, ImVec2 padding = ImVec2(0, 0));

struct CompareOptions {
  int channel_tolerance = 0;       // a pixel is bad when any channel differs by more than this
  double max_bad_fraction = 0.0;   // allowed fraction of bad pixels
};

// Compares two same-size 8-bit BGR images. On failure writes <name>_actual.png,
// <name>_expected.png and <name>_diff.png (amplified absolute difference) to FURROW_TEST_OUTPUT_DIR.
::testing::AssertionResult images_match(const cv::Mat& actual, const cv::Mat& expected, const std::string& name,
                                        const CompareOptions& options = {});

// Compares against tests/data/golden/<name>.png. With FURROW_UPDATE_GOLDEN=1 in the environment it
// (re)writes the golden file instead and succeeds — look at the PNG before committing it.
::testing::AssertionResult matches_golden(const cv::Mat& actual, const std::string& name,
                                          const CompareOptions& options = {});

// Pixel helpers for checks against independently computed colours.
cv::Vec3b to_bgr(ImU32 colour);                           // IM_COL32(r,g,b,a) -> (b,g,r), alpha ignored
cv::Vec3b pixel_at(const cv::Mat& bgr, ImVec2 screen);   // the pixel containing the screen point
bool colour_near(cv::Vec3b a, cv::Vec3b b, int tolerance);
// Columns of row `y` (from x0 to x1 exclusive) whose colour is within tolerance of `colour`.
std::vector<int> columns_with_colour(const cv::Mat& bgr, int y, int x0, int x1, cv::Vec3b colour, int tolerance);

// Directory for test artefacts (created on demand).
std::string output_dir();

}  // namespace furrow::test
