#include "widgets/gl/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <dlfcn.h>
#include <link.h>

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace furrow::widgets {

struct EglContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
  GLuint fbo = 0, color = 0, depth = 0;
};

namespace {
[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("headless OpenGL (EGL) unavailable: " + what + " (error 0x" +
                           [] {
                             char buf[16];
                             std::snprintf(buf, sizeof buf, "%x", eglGetError());
                             return std::string(buf);
                           }() +
                           "); install libegl-mesa0 and libgl1-mesa-dri");
}
// Keeps Mesa's driver (and the LLVM it links) loaded once EGL has opened it. Mesa unloads it
// at eglTerminate; its few exit-time allocations are then left without a module name, so neither
// a crash stack nor a leak report could say they are the driver's (tests/lsan.supp names it).
// Drivers are process-lifetime in practice anyway; this costs nothing.
void pin_gl_driver() {
  std::vector<std::string> names;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* out) {
        const char* n = info->dlpi_name;
        if (n && (std::strstr(n, "/dri/") || std::strstr(n, "libLLVM") || std::strstr(n, "libgallium")))
          static_cast<std::vector<std::string>*>(out)->emplace_back(n);
        return 0;
      },
      &names);
  for (const std::string& n : names) dlopen(n.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}

}  // namespace

EglContext::EglContext(int width, int height) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) fail("no eglGetPlatformDisplayEXT");
  impl_->display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (impl_->display == EGL_NO_DISPLAY) fail("no surfaceless display");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(impl_->display, &major, &minor)) fail("eglInitialize");
  pin_gl_driver();
  if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI");
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                                   EGL_DEPTH_SIZE, 24, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(impl_->display, config_attribs, &config, 1, &n) || n < 1) fail("no pbuffer config");
  const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3, EGL_NONE};
  impl_->context = eglCreateContext(impl_->display, config, EGL_NO_CONTEXT, ctx_attribs);
  if (impl_->context == EGL_NO_CONTEXT) fail("eglCreateContext 3.3");
  const EGLint pb_attribs[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
  impl_->surface = eglCreatePbufferSurface(impl_->display, config, pb_attribs);
  if (impl_->surface == EGL_NO_SURFACE) fail("eglCreatePbufferSurface");
  make_current();
  // Render into an FBO of our own so the read-back format and size never depend on the pbuffer.
  glGenFramebuffers(1, &impl_->fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
  glGenRenderbuffers(1, &impl_->color);
  glBindRenderbuffer(GL_RENDERBUFFER, impl_->color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, impl_->color);
  glGenRenderbuffers(1, &impl_->depth);
  glBindRenderbuffer(GL_RENDERBUFFER, impl_->depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, impl_->depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) fail("framebuffer incomplete");
  glViewport(0, 0, width, height);
}

EglContext::~EglContext() {
  if (impl_->display != EGL_NO_DISPLAY) {
    eglMakeCurrent(impl_->display, impl_->surface, impl_->surface, impl_->context);
    if (impl_->fbo) glDeleteFramebuffers(1, &impl_->fbo);
    if (impl_->color) glDeleteRenderbuffers(1, &impl_->color);
    if (impl_->depth) glDeleteRenderbuffers(1, &impl_->depth);
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (impl_->surface != EGL_NO_SURFACE) eglDestroySurface(impl_->display, impl_->surface);
    if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
    eglTerminate(impl_->display);
  }
}

void EglContext::make_current() {
  if (!eglMakeCurrent(impl_->display, impl_->surface, impl_->surface, impl_->context)) fail("eglMakeCurrent");
  if (impl_->fbo) glBindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
}

cv::Mat EglContext::read_pixels_bgr() const {
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
  glFinish();
  cv::Mat rgba(height_, width_, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);  // GL's origin is bottom-left
  return bgr;
}

std::string EglContext::renderer() const {
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return r ? r : "unknown";
}

}  // namespace furrow::widgets
