// ImageView: shows a cv::Mat as an OpenGL texture inside any ImGui window, with zoom/pan,
// a pixel inspector and named, toggleable overlay layers (points, polylines, polygons, labels,
// segments/arrows and a coloured mask). Knows nothing about what the image means.
//
// Coordinates: overlay and inspector coordinates are image pixels in OpenCV's convention —
// the centre of pixel (col, row) is at (col, row); the image spans [-0.5, w-0.5] x [-0.5, h-0.5].
// Screen coordinates are ImGui's (framebuffer pixels when DisplayFramebufferScale is 1).
// Threading: UI thread only (it owns GL textures); set_image() copies, so callers may reuse buffers.
#pragma once
#include <imgui.h>

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace furrow::widgets {

struct OverlayPoint {
  cv::Point2f position;     // image pixels
  float radius_px = 3.0f;   // screen pixels (does not scale with zoom)
  ImU32 colour = IM_COL32(255, 220, 0, 255);
  bool filled = true;       // filled disc, else a ring
};

struct OverlayPolyline {
  std::vector<cv::Point2f> points;  // image pixels
  ImU32 colour = IM_COL32(0, 200, 255, 255);
  float thickness_px = 1.5f;
  bool closed = false;
};

struct OverlayPolygon {
  std::vector<cv::Point2f> points;  // image pixels; the fill is right for convex polygons only, the outline for any
  ImU32 fill_colour = IM_COL32(0, 200, 255, 60);
  ImU32 outline_colour = IM_COL32(0, 200, 255, 255);
  float thickness_px = 1.5f;
};

struct OverlayLabel {
  cv::Point2f position;  // image pixels: the label's top-left corner
  std::string text;
  ImU32 colour = IM_COL32(255, 255, 255, 255);
  bool background = true;  // dark box behind the text for legibility on any image
};

struct OverlaySegment {
  cv::Point2f from, to;  // image pixels
  ImU32 colour = IM_COL32(255, 80, 80, 255);
  float thickness_px = 1.5f;
  bool arrow_head = false;     // draw a head at `to` (residual vectors)
  float length_scale = 1.0f;   // draws from + (to - from) * length_scale: exaggerate small residuals
};

// A named group of overlay primitives; the checkbox strip toggles `visible`.
struct OverlayLayer {
  std::string name;
  bool visible = true;
  std::vector<OverlayPoint> points;
  std::vector<OverlayPolyline> polylines;
  std::vector<OverlayPolygon> polygons;
  std::vector<OverlayLabel> labels;
  std::vector<OverlaySegment> segments;

  void clear();  // removes all primitives (keeps name and visibility)
  OverlayLayer& add_point(cv::Point2f p, float radius_px = 3.0f, ImU32 colour = IM_COL32(255, 220, 0, 255));
  OverlayLayer& add_polyline(std::vector<cv::Point2f> pts, ImU32 colour = IM_COL32(0, 200, 255, 255),
                             float thickness_px = 1.5f, bool closed = false);
  OverlayLayer& add_polygon(std::vector<cv::Point2f> pts, ImU32 fill = IM_COL32(0, 200, 255, 60),
                            ImU32 outline = IM_COL32(0, 200, 255, 255));
  OverlayLayer& add_label(cv::Point2f top_left, std::string text, ImU32 colour = IM_COL32(255, 255, 255, 255));
  OverlayLayer& add_segment(cv::Point2f from, cv::Point2f to, ImU32 colour = IM_COL32(255, 80, 80, 255),
                            float thickness_px = 1.5f);
  OverlayLayer& add_arrow(cv::Point2f from, cv::Point2f to, ImU32 colour = IM_COL32(255, 80, 80, 255),
                          float length_scale = 1.0f, float thickness_px = 1.5f);
};

struct ImageViewOptions {
  bool show_toolbar = true;     // Fit / 1:1 buttons, zoom read-out and the layer checkbox strip above the image
  bool show_inspector = true;   // one line below the image: pixel coordinates and values under the cursor
  bool tooltip_inspector = false;  // also show the inspector as a tooltip next to the cursor
  ImU32 background = IM_COL32(24, 24, 27, 255);  // canvas colour around the image
  double wheel_zoom_factor = 1.2;  // scale multiplier per mouse-wheel notch (and per +/- key)
  double min_scale = 1.0 / 64.0;   // zoom limits (screen pixels per image pixel)
  double max_scale = 64.0;
  bool fit_on_new_size = true;     // refit when set_image() changes the image size
};

// Zoom and centre of a view, to lock two views together (stereo pairs, before/after).
struct ImageViewState {
  double scale = 1.0;        // screen pixels per image pixel
  cv::Point2d centre_image;  // image point shown at the canvas centre
};

// What happened in the last draw() call.
struct ImageViewEvents {
  bool hovered = false;          // cursor over the canvas
  bool cursor_in_image = false;  // cursor over an image pixel
  cv::Point2d cursor_image;      // cursor in image coordinates (valid when hovered)
  cv::Point hovered_pixel{-1, -1};  // integer pixel under the cursor (valid when cursor_in_image)
  bool clicked = false;          // left click released without dragging
  cv::Point2d click_image;       // where, in image coordinates
  bool view_changed = false;     // zoom or pan changed this frame
};

class ImageView {
 public:
  explicit ImageView(ImageViewOptions options = {});
  ~ImageView();  // deletes GL textures: destroy on the UI thread with the GL context current
  ImageView(const ImageView&) = delete;
  ImageView& operator=(const ImageView&) = delete;

  // Accepts CV_8UC1 (gray), CV_8UC3 (BGR), CV_8UC4 (BGRA), CV_32FC1/CV_64FC1 (mapped min..max to black..white;
  // with min == max the image's own range is used), CV_16UC1 (mapped like float). Copies the data; the texture is
  // uploaded on the next draw(). Throws furrow::Error for other types.
  void set_image(const cv::Mat& image);
  void set_image(const cv::Mat& image, double min_value, double max_value);
  // Changes the float mapping without a new image (re-uploads once).
  void set_value_range(double min_value, double max_value);
  void clear_image();
  const cv::Mat& image() const;  // the copy held (original type, for the inspector)
  uint64_t generation() const;   // bumps on every set_image / set_value_range / clear_image
  uint64_t uploads() const;      // how many texture uploads happened (tests check "only when it changes")

  // Overlay layers, drawn in creation order. layer() creates it on first use.
  OverlayLayer& layer(const std::string& name);
  OverlayLayer* find_layer(const std::string& name);
  void remove_layer(const std::string& name);
  void clear_layers();
  // A mask drawn as a second texture: pixels where mask != 0 get `colour` blended with `alpha`.
  // mask must be CV_8UC1 with the image's size (checked at draw time; mismatched masks are not drawn).
  void set_mask(const cv::Mat& mask, ImU32 colour, float alpha, const std::string& name = "mask");
  void set_mask_style(ImU32 colour, float alpha);  // restyle without re-upload
  void clear_mask();
  bool mask_visible() const;
  void set_mask_visible(bool visible);

  // View. Scale = screen pixels per image pixel.
  void fit();                                     // whole image visible, centred (applied at next draw if no canvas yet)
  void set_scale(double scale);                   // about the canvas centre
  void zoom_at(ImVec2 screen_anchor, double factor);  // keeps the image point under screen_anchor fixed
  void pan(ImVec2 screen_delta);
  double scale() const;
  ImVec2 image_to_screen(cv::Point2d image_pt) const;
  cv::Point2d screen_to_image(ImVec2 screen_pt) const;
  // Copy the view of one ImageView to another: b.set_view_state(a.view_state()) after a.draw().
  ImageViewState view_state() const;
  void set_view_state(const ImageViewState& state);
  // Screen rectangle of the canvas (image area) in the last draw().
  ImVec2 canvas_min() const;
  ImVec2 canvas_max() const;

  // Draws toolbar, canvas and inspector inside the current window. size <= 0 in a component
  // means "fill the available space" in that direction. Handles mouse and keys when hovered:
  // wheel = zoom about the cursor, left/middle drag = pan, F = fit, 1 = 1:1, +/- = zoom.
  ImageViewEvents draw(const char* id, ImVec2 size);

  ImageViewOptions& options();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow::widgets
