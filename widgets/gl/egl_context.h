// A headless OpenGL context on Mesa's surfaceless EGL platform: no X server, no window.
// Used by `furrow screenshot`, the docs and every widget and panel test.
#pragma once
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace furrow::widgets {

class EglContext {
 public:
  // Creates a 3.3 desktop-GL context with a width x height framebuffer object bound.
  // Throws std::runtime_error with EGL's reason when the platform is missing.
  EglContext(int width, int height);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  void make_current();
  // Reads the bound framebuffer back as an 8-bit BGR image, top row first.
  cv::Mat read_pixels_bgr() const;
  std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
};

}  // namespace furrow::widgets
