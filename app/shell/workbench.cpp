#include "app/shell/workbench.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "app/shell/shell.h"
#include "app/shell/style.h"

namespace furrow::app {

namespace {

// The GLFW window and the ImGui backends, torn down in the right order on every exit path.
struct Window {
  GLFWwindow* handle = nullptr;
  bool imgui_glfw = false, imgui_gl = false;
  ~Window() {
    if (imgui_gl) ImGui_ImplOpenGL3_Shutdown();
    if (imgui_glfw) ImGui_ImplGlfw_Shutdown();
    if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
    if (handle) glfwDestroyWindow(handle);
    glfwTerminate();
  }
};

void on_drop(GLFWwindow* window, int count, const char** paths) {
  auto* shell = static_cast<Shell*>(glfwGetWindowUserPointer(window));
  std::vector<std::filesystem::path> files(paths, paths + count);
  shell->add_files(files);
}

}  // namespace

int run_workbench(const std::string& workspace_dir) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
    std::cerr << "furrow: no display to open the workbench on. Run it under a virtual display:\n"
                 "  xvfb-run -a furrow\n"
                 "or render a panel to a PNG without any display:\n"
                 "  furrow screenshot --panel Workspace --out shot.png\n";
    return 3;
  }
  glfwSetErrorCallback([](int code, const char* text) { std::cerr << "furrow: GLFW error " << code << ": " << text << "\n"; });
  if (!glfwInit()) {
    std::cerr << "furrow: cannot initialise GLFW; is DISPLAY=" << (std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "")
              << " reachable? (try xvfb-run -a furrow)\n";
    return 3;
  }
  Window window;
  const auto settings_path = Settings::default_path();
  std::string settings_problem;
  const bool first_start = !std::filesystem::exists(settings_path);
  Settings settings = Settings::load(settings_path, &settings_problem);
  if (first_start) {
    // First start: most of the screen, so the image gets room; later starts restore the user's size.
    int x = 0, y = 0, w = 0, h = 0;
    if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) {
      glfwGetMonitorWorkarea(monitor, &x, &y, &w, &h);
      // Without a window manager there is no work area: fall back to the screen mode.
      if (const GLFWvidmode* mode = glfwGetVideoMode(monitor); (w <= 0 || h <= 0) && mode) w = mode->width, h = mode->height;
    }
    if (w > 0 && h > 0) {
      settings.window_width = std::max(960, w * 9 / 10);
      settings.window_height = std::max(640, h * 9 / 10);
    }
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  window.handle = glfwCreateWindow(settings.window_width, settings.window_height, "Furrow", nullptr, nullptr);
  if (!window.handle) {
    std::cerr << "furrow: cannot create an OpenGL 3.3 window (install libgl1-mesa-dri)\n";
    return 3;
  }
  glfwMakeContextCurrent(window.handle);
  glfwSwapInterval(1);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().ConfigFlags |= ImGuiConfigFlags_NavEnableKeyboard;
  window.imgui_glfw = ImGui_ImplGlfw_InitForOpenGL(window.handle, true);
  window.imgui_gl = ImGui_ImplOpenGL3_Init("#version 330");

  float xscale = 1, yscale = 1;
  glfwGetWindowContentScale(window.handle, &xscale, &yscale);
  const float scale = settings.ui_scale > 0 ? settings.ui_scale : std::max(1.0f, xscale);

  Shell::Platform platform;
  platform.set_title = [&window](const std::string& t) { glfwSetWindowTitle(window.handle, t.c_str()); };
  platform.request_quit = [&window] { glfwSetWindowShouldClose(window.handle, GLFW_TRUE); };
  Shell shell(std::move(settings), settings_path, platform);
  shell.set_ui_scale(scale);
  if (!settings_problem.empty()) shell.context().log.warn(settings_problem);
  glfwSetWindowUserPointer(window.handle, &shell);
  glfwSetDropCallback(window.handle, on_drop);

  if (!workspace_dir.empty()) {
    if (!shell.open_workspace(workspace_dir)) shell.open_demo();
  } else {
    shell.open_demo();
  }

  std::string theme;
  while (!glfwWindowShouldClose(window.handle)) {
    // Sleep while nothing happens, but keep drawing while jobs report progress.
    if (shell.context().jobs.active_count() > 0)
      glfwPollEvents();
    else
      glfwWaitEventsTimeout(0.25);
    if (shell.fonts_dirty() || theme != shell.context().settings.theme) {
      theme = shell.context().settings.theme;
      ImGui_ImplOpenGL3_DestroyFontsTexture();
      shell.context().log.info("font: " + load_fonts(shell.ui_scale()));
      apply_theme(theme, shell.ui_scale());
      ImGui_ImplOpenGL3_CreateFontsTexture();
      shell.fonts_rebuilt();
    }
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    shell.draw_frame();
    ImGui::Render();
    int w = 0, h = 0;
    glfwGetFramebufferSize(window.handle, &w, &h);
    glViewport(0, 0, w, h);
    const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
    glClearColor(bg.x, bg.y, bg.z, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glfwSwapBuffers(window.handle);
  }
  int ww = 0, wh = 0;
  glfwGetWindowSize(window.handle, &ww, &wh);
  shell.context().settings.window_width = ww;
  shell.context().settings.window_height = wh;
  shell.save_settings();
  if (shell.context().workspace.dirty()) {
    try {
      shell.context().workspace.autosave();
      std::cerr << "furrow: unsaved changes kept in " << (shell.context().workspace.root() / io::Workspace::kAutosaveName)
                << "; they are recovered the next time this workspace is opened\n";
    } catch (const std::exception&) {
    }
  }
  return 0;
}

}  // namespace furrow::app
