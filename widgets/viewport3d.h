// Viewport3D: a VTK scene rendered into an OpenGL framebuffer object and shown as an ImGui image,
// with orbit (left drag), pan (middle or shift+left drag) and zoom (wheel) by mouse.
// Scene API in plain OpenCV types; VTK stays behind the pimpl so including this header is cheap.
// Conventions: poses are 4x4 rigid transforms world_from_<frame>; cameras follow OpenCV
// (x right, y down, z forward); lengths in metres.
// Threading: UI thread only (VTK and GL objects live in the UI's GL context).
#pragma once
#include <imgui.h>

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace furrow::widgets {

struct ViewportOptions {
  cv::Vec3f background_rgb{0.11f, 0.12f, 0.14f};  // clear colour, 0..1
  cv::Vec3f background_top_rgb{0.20f, 0.22f, 0.26f};  // gradient top colour (same as background = flat)
  double orbit_deg_per_px = 0.4;   // mouse sensitivity for orbit
  double wheel_zoom_factor = 1.15; // dolly factor per wheel notch
  bool show_hint = true;           // one line of mouse help over the view's bottom edge while hovered
};

struct ViewportCamera {
  cv::Vec3d position{0, 0, 5};     // world
  cv::Vec3d focal_point{0, 0, 0};  // world point the view orbits about
  cv::Vec3d view_up{0, 1, 0};      // world
  double vertical_fov_deg = 30.0;  // full vertical field of view
};

class Viewport3D {
 public:
  explicit Viewport3D(ViewportOptions options = {});
  ~Viewport3D();  // releases VTK/GL resources: destroy on the UI thread with the GL context current
  Viewport3D(const Viewport3D&) = delete;
  Viewport3D& operator=(const Viewport3D&) = delete;

  // ---- scene (each add returns an id usable with set_visible / remove) ----
  void clear();
  // Points in world coordinates; colours (BGR, 8-bit) per point or empty for `colour_rgb`.
  int add_points(const std::vector<cv::Point3f>& xyz, const std::vector<cv::Vec3b>& colours_bgr = {},
                 float point_size_px = 3.0f, cv::Vec3f colour_rgb = {0.9f, 0.9f, 0.9f});
  // Nx3 CV_32F (or CV_64F) matrix of points, optional Nx3 CV_8U BGR colours.
  int add_points(const cv::Mat& xyz, const cv::Mat& colours_bgr = {}, float point_size_px = 3.0f,
                 cv::Vec3f colour_rgb = {0.9f, 0.9f, 0.9f});
  // Independent segments (pairs of endpoints).
  int add_lines(const std::vector<std::pair<cv::Point3f, cv::Point3f>>& segments, cv::Vec3f colour_rgb,
                float width_px = 1.5f);
  int add_polyline(const std::vector<cv::Point3f>& points, cv::Vec3f colour_rgb, float width_px = 1.5f,
                   bool closed = false);
  // A camera pyramid: apex at the camera centre, base at depth_m with the given fields of view.
  int add_frustum(const cv::Matx44d& world_from_camera, double horizontal_fov_deg, double aspect_w_over_h,
                  double depth_m, cv::Vec3f colour_rgb = {1.0f, 0.75f, 0.2f});
  // A planar target: width_m along the board's x, height_m along its y, origin at a corner; filled translucent.
  int add_board(const cv::Matx44d& world_from_board, double width_m, double height_m,
                cv::Vec3f colour_rgb = {0.4f, 0.7f, 1.0f}, double opacity = 0.35);
  // x (red), y (green), z (blue) axes of a frame.
  int add_axes(const cv::Matx44d& world_from_frame, double length_m = 0.1);
  // A flat grid in the world z = 0 plane (or y = 0 if `y_up`), size_m across, one line per step_m.
  int add_ground_grid(double size_m = 10.0, double step_m = 1.0, bool y_up = false);
  void set_visible(int id, bool visible);
  void remove(int id);
  size_t object_count() const;

  // ---- camera ----
  void reset_camera();  // frame all visible objects, keep the viewing direction
  void set_camera(const ViewportCamera& camera);
  ViewportCamera camera() const;
  void orbit(double azimuth_deg, double elevation_deg);  // about the focal point
  void pan(double dx_px, double dy_px);                  // in screen pixels of the last draw
  void zoom(double factor);                              // > 1 moves closer

  // Renders the scene at `size` (<= 0 = available space) and shows it; handles the mouse when hovered.
  // Returns true when hovered.
  bool draw(const char* id, ImVec2 size);
  // Screen rectangle of the image in the last draw().
  ImVec2 image_min() const;
  ImVec2 image_max() const;
  uint64_t renders() const;  // how many times VTK rendered (re-renders only when scene, camera or size change)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow::widgets
