// A 2-D OpenGL texture owned by a widget: uploads 8-bit gray/BGR/BGRA cv::Mats and hands out an ImTextureID.
// UI thread only; the GL context must be current when uploading or destroying.
#pragma once
#include <imgui.h>

#include <opencv2/core.hpp>

namespace furrow::widgets::gl {

enum class GrayMode {
  Luminance,  // gray value g shows as (g, g, g, 1)
  AlphaMask,  // gray value a shows as (1, 1, 1, a): tint with ImGui's vertex colour
};

class Texture {
 public:
  Texture() = default;
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;

  // image: CV_8UC1, CV_8UC3 (BGR) or CV_8UC4 (BGRA). Reallocates only when size or format changes.
  void upload(const cv::Mat& image, GrayMode gray_mode = GrayMode::Luminance);
  void destroy();
  bool valid() const { return id_ != 0; }
  int width() const { return width_; }
  int height() const { return height_; }
  ImTextureID imgui_id() const { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(id_)); }
  unsigned int gl_id() const { return id_; }

 private:
  unsigned int id_ = 0;
  int width_ = 0, height_ = 0, type_ = -1;
  GrayMode mode_ = GrayMode::Luminance;
};

}  // namespace furrow::widgets::gl
