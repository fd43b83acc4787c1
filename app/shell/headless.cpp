#include "app/shell/headless.h"

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include <GL/gl.h>

#include "app/shell/shell.h"
#include "app/shell/style.h"
#include "widgets/gl/egl_context.h"

namespace furrow::app {

struct HeadlessWorkbench::Impl {
  widgets::EglContext gl;
  ImGuiContext* imgui = nullptr;
  std::unique_ptr<Shell> shell;
  float scale;
  std::string theme;
  Impl(int w, int h, float s) : gl(w, h), scale(s) {}
};

HeadlessWorkbench::HeadlessWorkbench(int width, int height, const std::filesystem::path& settings_path, float scale)
    : impl_(std::make_unique<Impl>(width, height, scale)) {
  IMGUI_CHECKVERSION();
  impl_->imgui = ImGui::CreateContext();
  ImGui::SetCurrentContext(impl_->imgui);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DeltaTime = 1.0f / 60.0f;
  io.IniFilename = nullptr;
  // The GLFW backend's key codes, so tests press the same keys a user would.
  io.KeyMap[ImGuiKey_Tab] = 258;
  io.KeyMap[ImGuiKey_LeftArrow] = 263;
  io.KeyMap[ImGuiKey_RightArrow] = 262;
  io.KeyMap[ImGuiKey_UpArrow] = 265;
  io.KeyMap[ImGuiKey_DownArrow] = 264;
  io.KeyMap[ImGuiKey_PageUp] = 266;
  io.KeyMap[ImGuiKey_PageDown] = 267;
  io.KeyMap[ImGuiKey_Home] = 268;
  io.KeyMap[ImGuiKey_End] = 269;
  io.KeyMap[ImGuiKey_Delete] = 261;
  io.KeyMap[ImGuiKey_Backspace] = 259;
  io.KeyMap[ImGuiKey_Space] = 32;
  io.KeyMap[ImGuiKey_Enter] = 257;
  io.KeyMap[ImGuiKey_Escape] = 256;
  io.KeyMap[ImGuiKey_A] = 'A';
  io.KeyMap[ImGuiKey_C] = 'C';
  io.KeyMap[ImGuiKey_V] = 'V';
  io.KeyMap[ImGuiKey_X] = 'X';
  io.KeyMap[ImGuiKey_Y] = 'Y';
  io.KeyMap[ImGuiKey_Z] = 'Z';
  Settings settings = Settings::load(settings_path);
  impl_->shell = std::make_unique<Shell>(std::move(settings), settings_path, Shell::Platform{}, /*headless=*/true);
  impl_->shell->set_ui_scale(scale);
  impl_->shell->fonts_rebuilt();
  load_fonts(scale);
  impl_->theme = impl_->shell->context().settings.theme;
  apply_theme(impl_->theme, scale);
  ImGui_ImplOpenGL3_Init("#version 330");
}

HeadlessWorkbench::~HeadlessWorkbench() {
  ImGui::SetCurrentContext(impl_->imgui);
  impl_->shell.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(impl_->imgui);
}

Shell& HeadlessWorkbench::shell() { return *impl_->shell; }
ImGuiIO& HeadlessWorkbench::io() {
  ImGui::SetCurrentContext(impl_->imgui);
  return ImGui::GetIO();
}

cv::Mat HeadlessWorkbench::render(int frames, const std::string& panel_alone) {
  ImGui::SetCurrentContext(impl_->imgui);
  impl_->gl.make_current();
  for (int i = 0; i < std::max(2, frames); ++i) {
    if (impl_->shell->fonts_dirty() || impl_->shell->context().settings.theme != impl_->theme) {
      ImGui_ImplOpenGL3_DestroyFontsTexture();
      load_fonts(impl_->shell->ui_scale());
      impl_->theme = impl_->shell->context().settings.theme;
      apply_theme(impl_->theme, impl_->shell->ui_scale());
      ImGui_ImplOpenGL3_CreateFontsTexture();
      impl_->shell->fonts_rebuilt();
    }
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    if (panel_alone.empty())
      impl_->shell->draw_frame();
    else
      impl_->shell->draw_panel_alone(panel_alone);
    ImGui::Render();
    impl_->gl.make_current();
    glViewport(0, 0, impl_->gl.width(), impl_->gl.height());
    const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
    glClearColor(bg.x, bg.y, bg.z, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
  return impl_->gl.read_pixels_bgr();
}

}  // namespace furrow::app
