// Texture upload with GL state saved and restored, so ImGui's backend and VTK see no change.
#include "widgets/gl/texture.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include "core/util/error.h"

namespace furrow::widgets::gl {

Texture::~Texture() { destroy(); }

void Texture::destroy() {
  if (id_) {
    GLuint id = id_;
    glDeleteTextures(1, &id);
  }
  id_ = 0;
  width_ = height_ = 0;
  type_ = -1;
}

void Texture::upload(const cv::Mat& image, GrayMode gray_mode) {
  require(image.type() == CV_8UC1 || image.type() == CV_8UC3 || image.type() == CV_8UC4,
          "texture upload needs an 8-bit 1, 3 or 4 channel image");
  cv::Mat data = image.isContinuous() ? image : image.clone();
  GLint prev_texture = 0, prev_unpack_alignment = 4, prev_row_length = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &prev_texture);
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &prev_unpack_alignment);
  glGetIntegerv(GL_UNPACK_ROW_LENGTH, &prev_row_length);
  // The pixel unpack buffer would turn the data pointer into an offset.
  GLint prev_unpack_buffer = 0;
  glGetIntegerv(GL_PIXEL_UNPACK_BUFFER_BINDING, &prev_unpack_buffer);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);

  const bool realloc = id_ == 0 || width_ != data.cols || height_ != data.rows || type_ != data.type() ||
                       mode_ != gray_mode;
  if (id_ == 0) {
    GLuint id = 0;
    glGenTextures(1, &id);
    id_ = id;
  }
  glBindTexture(GL_TEXTURE_2D, id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  GLenum internal = GL_RGBA8, format = GL_BGRA;
  if (data.type() == CV_8UC1) {
    internal = GL_R8;
    format = GL_RED;
  } else if (data.type() == CV_8UC3) {
    internal = GL_RGB8;
    format = GL_BGR;
  }
  if (realloc) {
    glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal), data.cols, data.rows, 0, format, GL_UNSIGNED_BYTE, data.data);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    // Nearest when magnified so zoomed-in pixels stay crisp squares and 1:1 is exact;
    // mipmapped when minified so a zoomed-out 4K frame does not shimmer.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    if (data.type() == CV_8UC1) {
      const GLint lum[4] = {GL_RED, GL_RED, GL_RED, GL_ONE};
      const GLint mask[4] = {GL_ONE, GL_ONE, GL_ONE, GL_RED};
      glTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_RGBA, gray_mode == GrayMode::Luminance ? lum : mask);
    } else if (data.type() == CV_8UC3) {
      const GLint rgb1[4] = {GL_RED, GL_GREEN, GL_BLUE, GL_ONE};
      glTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_RGBA, rgb1);
    }
  } else {
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, data.cols, data.rows, format, GL_UNSIGNED_BYTE, data.data);
  }
  glGenerateMipmap(GL_TEXTURE_2D);
  width_ = data.cols;
  height_ = data.rows;
  type_ = data.type();
  mode_ = gray_mode;

  glBindTexture(GL_TEXTURE_2D, GLuint(prev_texture));
  glPixelStorei(GL_UNPACK_ALIGNMENT, prev_unpack_alignment);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, prev_row_length);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, GLuint(prev_unpack_buffer));
}

}  // namespace furrow::widgets::gl
