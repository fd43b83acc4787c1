// The workbench rendered without any display: an EGL context, an ImGui context with the
// OpenGL3 backend, and a Shell. Used by `furrow screenshot`, the docs and the app tests
// (tests drive input through io() between frames).
#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

struct ImGuiIO;

namespace furrow::app {

class Shell;

class HeadlessWorkbench {
 public:
  // settings_path: where this instance keeps its settings (a temp file for tests).
  HeadlessWorkbench(int width, int height, const std::filesystem::path& settings_path, float scale = 1.0f);
  ~HeadlessWorkbench();
  HeadlessWorkbench(const HeadlessWorkbench&) = delete;
  HeadlessWorkbench& operator=(const HeadlessWorkbench&) = delete;

  Shell& shell();
  ImGuiIO& io();
  // Renders `frames` frames (at least 2: ImGui sizes new windows on the second) of the whole
  // workbench, or of one panel alone when `panel_alone` is set, and returns the last as BGR.
  cv::Mat render(int frames = 3, const std::string& panel_alone = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow::app
