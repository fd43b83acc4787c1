// Headless ImGui harness implementation: see ui_harness.h.
#include "tests/support/ui_harness.h"

#include <GL/gl.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "widgets/gl/egl_context.h"

namespace furrow::test {

std::string output_dir() {
  std::filesystem::path dir = FURROW_TEST_OUTPUT_DIR;
  std::filesystem::create_directories(dir);
  return dir.string();
}

ImGuiHarness::ImGuiHarness(const HarnessOptions& options) : options_(options) {
  gl_ = std::make_unique<widgets::EglContext>(options.width, options.height);
  gl_->make_current();
  IMGUI_CHECKVERSION();
  imgui_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(imgui_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // tests never read or write imgui.ini
  io.LogFilename = nullptr;
  io.DisplaySize = ImVec2(float(options.width), float(options.height));
  io.DisplayFramebufferScale = ImVec2(1, 1);
  io.DeltaTime = 1.0f / 60.0f;
  for (int k = 0; k < ImGuiKey_COUNT; ++k) io.KeyMap[k] = k;
  if (options.dark_theme)
    ImGui::StyleColorsDark();
  else
    ImGui::StyleColorsLight();
  if (!options.font_path.empty()) {
    if (!io.Fonts->AddFontFromFileTTF(options.font_path.c_str(), options.font_size_px))
      throw std::runtime_error("cannot load font " + options.font_path);
  }
  if (!ImGui_ImplOpenGL3_Init("#version 330")) throw std::runtime_error("ImGui OpenGL3 backend init failed");
}

ImGuiHarness::~ImGuiHarness() {
  gl_->make_current();
  ImGui::SetCurrentContext(imgui_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(imgui_);
}

ImGuiIO& ImGuiHarness::io() {
  ImGui::SetCurrentContext(imgui_);
  return ImGui::GetIO();
}

void ImGuiHarness::frame(const std::function<void()>& body) {
  gl_->make_current();
  ImGui::SetCurrentContext(imgui_);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  body();
  ImGui::Render();
  gl_->make_current();  // a widget may have bound its own framebuffer; draw into ours
  glViewport(0, 0, options_.width, options_.height);
  const ImVec4& c = options_.clear_colour;
  glClearColor(c.x, c.y, c.z, c.w);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  ImGuiIO& io = ImGui::GetIO();
  io.MouseWheel = 0;
  io.MouseWheelH = 0;
}

void ImGuiHarness::frames(int n, const std::function<void()>& body) {
  for (int i = 0; i < n; ++i) frame(body);
}

cv::Mat ImGuiHarness::read_bgr() const { return gl_->read_pixels_bgr(); }

std::string ImGuiHarness::save_png(const std::string& name) const {
  const std::string path = output_dir() + "/" + name + ".png";
  cv::imwrite(path, read_bgr(), {cv::IMWRITE_PNG_COMPRESSION, 9});
  return path;
}

void ImGuiHarness::mouse_move(ImVec2 p) { io().MousePos = p; }
void ImGuiHarness::mouse_button(int button, bool down) { io().MouseDown[button] = down; }
void ImGuiHarness::mouse_wheel(float notches) { io().MouseWheel += notches; }
void ImGuiHarness::type_char(unsigned int c) { io().AddInputCharacter(c); }
void ImGuiHarness::key(ImGuiKey k, bool down) { io().KeysDown[io().KeyMap[k]] = down; }

void ImGuiHarness::wait(double seconds, const std::function<void()>& body) {
  ImGuiIO& io = this->io();
  const float dt = io.DeltaTime;
  io.DeltaTime = float(seconds);
  frame(body);
  this->io().DeltaTime = dt;
}

void ImGuiHarness::drag(ImVec2 from, ImVec2 to, const std::function<void()>& body, int steps, int button) {
  mouse_move(from);
  frame(body);
  mouse_button(button, true);
  frame(body);
  for (int i = 1; i <= steps; ++i) {
    const float t = float(i) / float(steps);
    mouse_move(ImVec2(from.x + (to.x - from.x) * t, from.y + (to.y - from.y) * t));
    frame(body);
  }
  mouse_button(button, false);
  frame(body);
}

void ImGuiHarness::click(ImVec2 p, const std::function<void()>& body, int button) {
  mouse_move(p);
  frame(body);
  mouse_button(button, true);
  frame(body);
  mouse_button(button, false);
  frame(body);
}

cv::Vec3b to_bgr(ImU32 c) {
  return cv::Vec3b(uchar((c >> IM_COL32_B_SHIFT) & 0xFF), uchar((c >> IM_COL32_G_SHIFT) & 0xFF),
                   uchar((c >> IM_COL32_R_SHIFT) & 0xFF));
}

cv::Vec3b pixel_at(const cv::Mat& bgr, ImVec2 p) {
  const int x = std::clamp(int(std::floor(p.x)), 0, bgr.cols - 1), y = std::clamp(int(std::floor(p.y)), 0, bgr.rows - 1);
  return bgr.at<cv::Vec3b>(y, x);
}

bool colour_near(cv::Vec3b a, cv::Vec3b b, int tolerance) {
  for (int i = 0; i < 3; ++i)
    if (std::abs(int(a[i]) - int(b[i])) > tolerance) return false;
  return true;
}

std::vector<int> columns_with_colour(const cv::Mat& bgr, int y, int x0, int x1, cv::Vec3b colour, int tolerance) {
  std::vector<int> out;
  for (int x = std::max(0, x0); x < std::min(bgr.cols, x1); ++x)
    if (colour_near(bgr.at<cv::Vec3b>(y, x), colour, tolerance)) out.push_back(x);
  return out;
}

void begin_fullscreen_window(const char* name, ImVec2 padding) {
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImGui::GetIO().DisplaySize);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, padding);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0.0f);
  ImGui::Begin(name, nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::PopStyleVar(3);
}

::testing::AssertionResult images_match(const cv::Mat& actual, const cv::Mat& expected, const std::string& name,
                                        const CompareOptions& options) {
  auto write_all = [&](const cv::Mat& diff) {
    const std::string base = output_dir() + "/" + name;
    cv::imwrite(base + "_actual.png", actual);
    cv::imwrite(base + "_expected.png", expected);
    if (!diff.empty()) cv::imwrite(base + "_diff.png", diff);
    return base;
  };
  if (actual.size() != expected.size() || actual.type() != expected.type()) {
    const std::string base = write_all(cv::Mat());
    return ::testing::AssertionFailure() << name << ": size/type differ (actual " << actual.cols << "x"
                                         << actual.rows << " type " << actual.type() << ", expected "
                                         << expected.cols << "x" << expected.rows << " type " << expected.type()
                                         << "); see " << base << "_*.png";
  }
  cv::Mat absdiff;
  cv::absdiff(actual, expected, absdiff);
  cv::Mat per_pixel_max = absdiff.reshape(1, int(absdiff.total()));
  cv::reduce(per_pixel_max, per_pixel_max, 1, cv::REDUCE_MAX);
  const int bad = cv::countNonZero(per_pixel_max > options.channel_tolerance);
  const double bad_fraction = double(bad) / double(actual.total());
  double max_diff = 0;
  cv::minMaxLoc(per_pixel_max, nullptr, &max_diff);
  if (bad_fraction <= options.max_bad_fraction) return ::testing::AssertionSuccess();
  cv::Mat diff_vis;
  cv::convertScaleAbs(absdiff, diff_vis, 8.0);
  const std::string base = write_all(diff_vis);
  return ::testing::AssertionFailure() << name << ": " << bad << " of " << actual.total()
                                       << " pixels differ by more than " << options.channel_tolerance
                                       << " (max difference " << max_diff << ", allowed fraction "
                                       << options.max_bad_fraction << "); see " << base << "_*.png";
}

::testing::AssertionResult matches_golden(const cv::Mat& actual, const std::string& name,
                                          const CompareOptions& options) {
  const std::string path = std::string(FURROW_TEST_DATA_DIR) + "/golden/" + name + ".png";
  const char* update = std::getenv("FURROW_UPDATE_GOLDEN");
  if (update && std::string(update) == "1") {
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    cv::imwrite(path, actual);
    return ::testing::AssertionSuccess() << "wrote " << path;
  }
  const cv::Mat expected = cv::imread(path, cv::IMREAD_COLOR);
  if (expected.empty())
    return ::testing::AssertionFailure() << "golden image " << path
                                         << " missing: run with FURROW_UPDATE_GOLDEN=1, then look at it";
  return images_match(actual, expected, name, options);
}

}  // namespace furrow::test
