// Viewport3D implementation: a vtkGenericOpenGLRenderWindow renders into the current GL context;
// at the end of each frame VTK blits its image into our framebuffer object, whose colour texture
// ImGui shows. VTK's cached GL state is reset before each render because ImGui changes GL state
// behind its back.
#include "widgets/viewport3d.h"

#include <GL/gl.h>
#include <GL/glext.h>
#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "core/util/error.h"

namespace furrow::widgets {

namespace {

cv::Point3d transform(const cv::Matx44d& T, cv::Point3d p) {
  return {T(0, 0) * p.x + T(0, 1) * p.y + T(0, 2) * p.z + T(0, 3),
          T(1, 0) * p.x + T(1, 1) * p.y + T(1, 2) * p.z + T(1, 3),
          T(2, 0) * p.x + T(2, 1) * p.y + T(2, 2) * p.z + T(2, 3)};
}

vtkSmartPointer<vtkActor> make_actor(vtkPolyData* data, bool use_scalars) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data);
  if (use_scalars) {
    mapper->ScalarVisibilityOn();
    mapper->SetColorModeToDirectScalars();
  } else {
    mapper->ScalarVisibilityOff();
  }
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->LightingOff();  // flat colours: points and lines carry no normals
  return actor;
}

// Segments as one poly data: points 2i, 2i+1 form line i.
vtkSmartPointer<vtkPolyData> segments_data(const std::vector<std::pair<cv::Point3d, cv::Point3d>>& segs) {
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> lines;
  for (const auto& [a, b] : segs) {
    const vtkIdType ia = pts->InsertNextPoint(a.x, a.y, a.z);
    const vtkIdType ib = pts->InsertNextPoint(b.x, b.y, b.z);
    const vtkIdType ids[2] = {ia, ib};
    lines->InsertNextCell(2, ids);
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(pts);
  data->SetLines(lines);
  return data;
}

// VTK 9.1 initialises GLEW, whose GLX part fails without an X display (EGL, tests, screenshots) although
// every GL entry point VTK needs is loaded; VTK then retries and logs that error on every render.
// An ErrorEvent observer replaces VTK's default output: drop that one message, pass the rest on.
void on_vtk_error(vtkObject*, unsigned long, void*, void* call_data) {
  const char* msg = static_cast<const char*>(call_data);
  if (!msg || std::strstr(msg, "GLEW could not be initialized")) return;
  std::fprintf(stderr, "VTK: %s\n", msg);
}

}  // namespace

struct Viewport3D::Impl {
  ViewportOptions options;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
  vtkSmartPointer<vtkRenderer> renderer = vtkSmartPointer<vtkRenderer>::New();
  std::map<int, std::vector<vtkSmartPointer<vtkActor>>> objects;
  int next_id = 1;
  GLuint fbo = 0, colour = 0, depth = 0;
  int fb_w = 0, fb_h = 0;
  bool dirty = true;
  bool camera_pending = true;  // frame the scene on first draw unless set_camera was called
  uint64_t renders = 0;
  ImVec2 image_min{0, 0}, image_max{0, 0};

  Impl() {
    renderer->GradientBackgroundOn();
    renderer->SetBackground(options.background_rgb[0], options.background_rgb[1], options.background_rgb[2]);
    renderer->SetBackground2(options.background_top_rgb[0], options.background_top_rgb[1],
                             options.background_top_rgb[2]);
  }

  ~Impl() {
    objects.clear();
    if (window) {
      window->RemoveRenderer(renderer);
      window->Finalize();
    }
    if (fbo) glDeleteFramebuffers(1, &fbo);
    if (colour) glDeleteTextures(1, &colour);
    if (depth) glDeleteRenderbuffers(1, &depth);
  }

  int add(std::vector<vtkSmartPointer<vtkActor>> actors) {
    const int id = next_id++;
    for (auto& a : actors) renderer->AddActor(a);
    objects[id] = std::move(actors);
    dirty = true;
    return id;
  }

  int add_segments(const std::vector<std::pair<cv::Point3d, cv::Point3d>>& segs, cv::Vec3f rgb, float width) {
    auto actor = make_actor(segments_data(segs), false);
    actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
    actor->GetProperty()->SetLineWidth(width);
    return add({actor});
  }

  void ensure_framebuffer(int w, int h) {
    if (!window) {
      window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
      vtkNew<vtkCallbackCommand> on_error;
      on_error->SetCallback(on_vtk_error);
      window->AddObserver(vtkCommand::ErrorEvent, on_error);
      window->SetMultiSamples(0);
      window->SetFrameBlitModeToBlitToCurrent();
      window->AddRenderer(renderer);
      window->SetIsCurrent(true);
      window->SetReadyForRendering(true);
      window->InitializeFromCurrentContext();
    }
    if (w == fb_w && h == fb_h && fbo) return;
    GLint prev_fbo = 0, prev_tex = 0, prev_rb = 0;
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
    glGetIntegerv(GL_RENDERBUFFER_BINDING, &prev_rb);
    if (!fbo) {
      glGenFramebuffers(1, &fbo);
      glGenTextures(1, &colour);
      glGenRenderbuffers(1, &depth);
    }
    glBindTexture(GL_TEXTURE_2D, colour);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    // ImGui blends with the texture's alpha: force opaque so a cleared alpha never shows through.
    const GLint rgb1[4] = {GL_RED, GL_GREEN, GL_BLUE, GL_ONE};
    glTexParameteriv(GL_TEXTURE_2D, GL_TEXTURE_SWIZZLE_RGBA, rgb1);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
    glBindTexture(GL_TEXTURE_2D, GLuint(prev_tex));
    glBindRenderbuffer(GL_RENDERBUFFER, GLuint(prev_rb));
    require(status == GL_FRAMEBUFFER_COMPLETE, "3-D view: OpenGL framebuffer incomplete (driver too old?)");
    fb_w = w;
    fb_h = h;
    dirty = true;
  }

  void render() {
    GLint prev_fbo = 0, vp[4] = {0, 0, 0, 0};
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &prev_fbo);
    glGetIntegerv(GL_VIEWPORT, vp);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    window->SetSize(fb_w, fb_h);
    if (camera_pending) {
      renderer->ResetCamera();
      camera_pending = false;
    }
    renderer->ResetCameraClippingRange();
    vtkOpenGLState* state = window->GetState();
    state->Reset();  // ImGui changed GL state since VTK last looked
    state->Push();
    window->Render();
    state->Pop();
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
    glViewport(vp[0], vp[1], vp[2], vp[3]);
    ++renders;
    dirty = false;
  }
};

Viewport3D::Viewport3D(ViewportOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->renderer->SetBackground(options.background_rgb[0], options.background_rgb[1], options.background_rgb[2]);
  impl_->renderer->SetBackground2(options.background_top_rgb[0], options.background_top_rgb[1],
                                  options.background_top_rgb[2]);
}
Viewport3D::~Viewport3D() = default;

void Viewport3D::clear() {
  impl_->renderer->RemoveAllViewProps();
  impl_->objects.clear();
  impl_->dirty = true;
}

int Viewport3D::add_points(const std::vector<cv::Point3f>& xyz, const std::vector<cv::Vec3b>& colours_bgr,
                           float point_size_px, cv::Vec3f colour_rgb) {
  require(colours_bgr.empty() || colours_bgr.size() == xyz.size(),
          "3-D view: " + std::to_string(colours_bgr.size()) + " colours for " + std::to_string(xyz.size()) +
              " points; give one colour per point or none");
  vtkNew<vtkPoints> pts;
  pts->SetNumberOfPoints(vtkIdType(xyz.size()));
  for (size_t i = 0; i < xyz.size(); ++i) pts->SetPoint(vtkIdType(i), xyz[i].x, xyz[i].y, xyz[i].z);
  vtkNew<vtkCellArray> verts;
  for (size_t i = 0; i < xyz.size(); ++i) {
    const vtkIdType id = vtkIdType(i);
    verts->InsertNextCell(1, &id);
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(pts);
  data->SetVerts(verts);
  if (!colours_bgr.empty()) {
    vtkNew<vtkUnsignedCharArray> rgb;
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(vtkIdType(colours_bgr.size()));
    for (size_t i = 0; i < colours_bgr.size(); ++i) {
      const unsigned char c[3] = {colours_bgr[i][2], colours_bgr[i][1], colours_bgr[i][0]};
      rgb->SetTypedTuple(vtkIdType(i), c);
    }
    data->GetPointData()->SetScalars(rgb);
  }
  auto actor = make_actor(data, !colours_bgr.empty());
  actor->GetProperty()->SetColor(colour_rgb[0], colour_rgb[1], colour_rgb[2]);
  actor->GetProperty()->SetPointSize(point_size_px);
  return impl_->add({actor});
}

int Viewport3D::add_points(const cv::Mat& xyz, const cv::Mat& colours_bgr, float point_size_px, cv::Vec3f colour_rgb) {
  require(xyz.empty() || (xyz.channels() == 1 && xyz.cols == 3) || (xyz.channels() == 3 && xyz.cols == 1),
          "3-D view: points must be an Nx3 matrix (or Nx1 with 3 channels)");
  cv::Mat p;
  xyz.reshape(1, int(xyz.total() * xyz.channels() / 3)).convertTo(p, CV_32F);
  std::vector<cv::Point3f> pts(size_t(p.rows));
  for (int i = 0; i < p.rows; ++i) pts[size_t(i)] = {p.at<float>(i, 0), p.at<float>(i, 1), p.at<float>(i, 2)};
  std::vector<cv::Vec3b> cols;
  if (!colours_bgr.empty()) {
    require(colours_bgr.depth() == CV_8U && colours_bgr.total() * colours_bgr.channels() == size_t(p.rows) * 3,
            "3-D view: colours must be Nx3 8-bit BGR, one row per point");
    cv::Mat c = colours_bgr.reshape(1, p.rows);
    cols.resize(size_t(p.rows));
    for (int i = 0; i < p.rows; ++i) cols[size_t(i)] = {c.at<uchar>(i, 0), c.at<uchar>(i, 1), c.at<uchar>(i, 2)};
  }
  return add_points(pts, cols, point_size_px, colour_rgb);
}

int Viewport3D::add_lines(const std::vector<std::pair<cv::Point3f, cv::Point3f>>& segments, cv::Vec3f colour_rgb,
                          float width_px) {
  std::vector<std::pair<cv::Point3d, cv::Point3d>> segs;
  segs.reserve(segments.size());
  for (const auto& [a, b] : segments) segs.emplace_back(cv::Point3d(a), cv::Point3d(b));
  return impl_->add_segments(segs, colour_rgb, width_px);
}

int Viewport3D::add_polyline(const std::vector<cv::Point3f>& points, cv::Vec3f colour_rgb, float width_px,
                             bool closed) {
  std::vector<std::pair<cv::Point3d, cv::Point3d>> segs;
  for (size_t i = 0; i + 1 < points.size(); ++i) segs.emplace_back(cv::Point3d(points[i]), cv::Point3d(points[i + 1]));
  if (closed && points.size() > 2) segs.emplace_back(cv::Point3d(points.back()), cv::Point3d(points.front()));
  return impl_->add_segments(segs, colour_rgb, width_px);
}

int Viewport3D::add_frustum(const cv::Matx44d& world_from_camera, double horizontal_fov_deg, double aspect,
                            double depth_m, cv::Vec3f colour_rgb) {
  const double hx = depth_m * std::tan(horizontal_fov_deg * CV_PI / 360.0), hy = hx / std::max(1e-6, aspect);
  const cv::Point3d apex = transform(world_from_camera, {0, 0, 0});
  const cv::Point3d c[4] = {transform(world_from_camera, {-hx, -hy, depth_m}),
                            transform(world_from_camera, {hx, -hy, depth_m}),
                            transform(world_from_camera, {hx, hy, depth_m}),
                            transform(world_from_camera, {-hx, hy, depth_m})};
  std::vector<std::pair<cv::Point3d, cv::Point3d>> segs;
  for (int i = 0; i < 4; ++i) {
    segs.emplace_back(apex, c[i]);
    segs.emplace_back(c[i], c[(i + 1) % 4]);
  }
  // A small triangle on the image's top edge (camera -y) tells up from down.
  const cv::Point3d t0 = transform(world_from_camera, {-hx * 0.4, -hy, depth_m});
  const cv::Point3d t1 = transform(world_from_camera, {hx * 0.4, -hy, depth_m});
  const cv::Point3d t2 = transform(world_from_camera, {0, -hy * 1.45, depth_m});
  segs.emplace_back(t0, t2);
  segs.emplace_back(t2, t1);
  return impl_->add_segments(segs, colour_rgb, 1.5f);
}

int Viewport3D::add_board(const cv::Matx44d& world_from_board, double width_m, double height_m, cv::Vec3f rgb,
                          double opacity) {
  const cv::Point3d c[4] = {transform(world_from_board, {0, 0, 0}), transform(world_from_board, {width_m, 0, 0}),
                            transform(world_from_board, {width_m, height_m, 0}),
                            transform(world_from_board, {0, height_m, 0})};
  vtkNew<vtkPoints> pts;
  for (const auto& p : c) pts->InsertNextPoint(p.x, p.y, p.z);
  vtkNew<vtkCellArray> quad;
  const vtkIdType ids[4] = {0, 1, 2, 3};
  quad->InsertNextCell(4, ids);
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(pts);
  data->SetPolys(quad);
  auto fill = make_actor(data, false);
  fill->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
  fill->GetProperty()->SetOpacity(opacity);
  std::vector<std::pair<cv::Point3d, cv::Point3d>> edges;
  for (int i = 0; i < 4; ++i) edges.emplace_back(c[i], c[(i + 1) % 4]);
  auto outline = make_actor(segments_data(edges), false);
  outline->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
  outline->GetProperty()->SetLineWidth(1.5f);
  return impl_->add({fill, outline});
}

int Viewport3D::add_axes(const cv::Matx44d& world_from_frame, double length_m) {
  const cv::Point3d o = transform(world_from_frame, {0, 0, 0});
  std::vector<std::pair<cv::Point3d, cv::Point3d>> segs = {{o, transform(world_from_frame, {length_m, 0, 0})},
                                                            {o, transform(world_from_frame, {0, length_m, 0})},
                                                            {o, transform(world_from_frame, {0, 0, length_m})}};
  auto data = segments_data(segs);
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  const unsigned char cols[3][3] = {{230, 70, 60}, {90, 200, 90}, {80, 140, 240}};
  for (const auto& c : cols) rgb->InsertNextTypedTuple(c);
  data->GetCellData()->SetScalars(rgb);
  auto actor = make_actor(data, true);
  actor->GetProperty()->SetLineWidth(2.5f);
  return impl_->add({actor});
}

int Viewport3D::add_ground_grid(double size_m, double step_m, bool y_up) {
  std::vector<std::pair<cv::Point3d, cv::Point3d>> segs;
  const double h = size_m / 2;
  const int n = int(std::floor(h / step_m));
  for (int i = -n; i <= n; ++i) {
    const double v = i * step_m;
    if (y_up) {
      segs.emplace_back(cv::Point3d(v, 0, -h), cv::Point3d(v, 0, h));
      segs.emplace_back(cv::Point3d(-h, 0, v), cv::Point3d(h, 0, v));
    } else {
      segs.emplace_back(cv::Point3d(v, -h, 0), cv::Point3d(v, h, 0));
      segs.emplace_back(cv::Point3d(-h, v, 0), cv::Point3d(h, v, 0));
    }
  }
  return impl_->add_segments(segs, {0.35f, 0.37f, 0.42f}, 1.0f);
}

void Viewport3D::set_visible(int id, bool visible) {
  auto it = impl_->objects.find(id);
  if (it == impl_->objects.end()) return;
  for (auto& a : it->second) a->SetVisibility(visible);
  impl_->dirty = true;
}

void Viewport3D::remove(int id) {
  auto it = impl_->objects.find(id);
  if (it == impl_->objects.end()) return;
  for (auto& a : it->second) impl_->renderer->RemoveActor(a);
  impl_->objects.erase(it);
  impl_->dirty = true;
}

size_t Viewport3D::object_count() const { return impl_->objects.size(); }

void Viewport3D::reset_camera() {
  impl_->renderer->ResetCamera();
  impl_->camera_pending = false;
  impl_->dirty = true;
}

void Viewport3D::set_camera(const ViewportCamera& c) {
  vtkCamera* cam = impl_->renderer->GetActiveCamera();
  cam->SetPosition(c.position[0], c.position[1], c.position[2]);
  cam->SetFocalPoint(c.focal_point[0], c.focal_point[1], c.focal_point[2]);
  cam->SetViewUp(c.view_up[0], c.view_up[1], c.view_up[2]);
  cam->SetViewAngle(c.vertical_fov_deg);
  cam->OrthogonalizeViewUp();
  impl_->camera_pending = false;
  impl_->dirty = true;
}

ViewportCamera Viewport3D::camera() const {
  vtkCamera* cam = impl_->renderer->GetActiveCamera();
  ViewportCamera c;
  cam->GetPosition(c.position.val);
  cam->GetFocalPoint(c.focal_point.val);
  cam->GetViewUp(c.view_up.val);
  c.vertical_fov_deg = cam->GetViewAngle();
  return c;
}

void Viewport3D::orbit(double azimuth_deg, double elevation_deg) {
  vtkCamera* cam = impl_->renderer->GetActiveCamera();
  cam->Azimuth(azimuth_deg);
  cam->Elevation(elevation_deg);
  cam->OrthogonalizeViewUp();
  impl_->dirty = true;
}

void Viewport3D::pan(double dx_px, double dy_px) {
  vtkCamera* cam = impl_->renderer->GetActiveCamera();
  const ViewportCamera c = camera();
  const cv::Vec3d forward = cv::normalize(c.focal_point - c.position);
  const cv::Vec3d right = cv::normalize(forward.cross(c.view_up));
  const cv::Vec3d up = right.cross(forward);
  const double dist = cv::norm(c.focal_point - c.position);
  const double h = std::max(1, impl_->fb_h);
  const double metres_per_px = 2.0 * dist * std::tan(c.vertical_fov_deg * CV_PI / 360.0) / h;
  // Dragging right moves the scene right, i.e. the camera left.
  const cv::Vec3d shift = (-dx_px * right + dy_px * up) * metres_per_px;
  const cv::Vec3d p = c.position + shift, f = c.focal_point + shift;
  cam->SetPosition(p.val);
  cam->SetFocalPoint(f.val);
  impl_->dirty = true;
}

void Viewport3D::zoom(double factor) {
  impl_->renderer->GetActiveCamera()->Dolly(factor);
  impl_->dirty = true;
}

bool Viewport3D::draw(const char* id, ImVec2 size) {
  Impl& s = *impl_;
  ImGui::PushID(id);
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImVec2 sz(size.x > 0 ? size.x : avail.x, size.y > 0 ? size.y : avail.y);
  sz.x = std::max(sz.x, 16.0f);
  sz.y = std::max(sz.y, 16.0f);
  const int w = int(sz.x * io.DisplayFramebufferScale.x), h = int(sz.y * io.DisplayFramebufferScale.y);

  const ImVec2 pos = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("viewport", sz,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle |
                             ImGuiButtonFlags_MouseButtonRight);
  const bool hovered = ImGui::IsItemHovered();
  if (ImGui::IsItemActive() && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
    const bool pan_drag = ImGui::IsMouseDown(ImGuiMouseButton_Middle) || ImGui::IsMouseDown(ImGuiMouseButton_Right) ||
                          (io.KeyShift && ImGui::IsMouseDown(ImGuiMouseButton_Left));
    if (pan_drag)
      pan(io.MouseDelta.x, io.MouseDelta.y);
    else
      orbit(-io.MouseDelta.x * s.options.orbit_deg_per_px, io.MouseDelta.y * s.options.orbit_deg_per_px);
  }
  if (hovered && io.MouseWheel != 0) zoom(std::pow(s.options.wheel_zoom_factor, double(io.MouseWheel)));
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) reset_camera();

  s.ensure_framebuffer(w, h);
  if (s.dirty) s.render();
  s.image_min = pos;
  s.image_max = ImVec2(pos.x + sz.x, pos.y + sz.y);
  ImGui::GetWindowDrawList()->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(s.colour)), s.image_min,
                                       s.image_max, ImVec2(0, 1), ImVec2(1, 0));
  if (s.options.show_hint && hovered && !ImGui::IsItemActive()) {
    // Overlaid while hovered, so the hint costs no layout space in small panels.
    const char* hint = "drag: orbit   shift/middle drag: pan   wheel: zoom   double-click: frame all";
    const ImVec2 ts = ImGui::CalcTextSize(hint);
    const ImVec2 p(s.image_min.x + 6, s.image_max.y - ts.y - 6);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect(s.image_min, s.image_max, true);
    dl->AddRectFilled(ImVec2(p.x - 4, p.y - 2), ImVec2(p.x + ts.x + 4, p.y + ts.y + 2), IM_COL32(0, 0, 0, 150), 3);
    dl->AddText(p, IM_COL32(220, 220, 220, 255), hint);
    dl->PopClipRect();
  }
  ImGui::PopID();
  return hovered;
}

ImVec2 Viewport3D::image_min() const { return impl_->image_min; }
ImVec2 Viewport3D::image_max() const { return impl_->image_max; }
uint64_t Viewport3D::renders() const { return impl_->renders; }

}  // namespace furrow::widgets
