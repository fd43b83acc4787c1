#include "app/panels/cloud_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/cloud/cloud_file.h"
#include "widgets/param_edit.h"
#include "widgets/plots.h"
#include "widgets/viewport3d.h"

namespace furrow::app {

namespace {

constexpr const char* kColourings[] = {"height", "ring", "intensity"};

cv::Vec3b bgr_of(ImU32 c) {
  return {static_cast<uchar>((c >> IM_COL32_B_SHIFT) & 0xff), static_cast<uchar>((c >> IM_COL32_G_SHIFT) & 0xff),
          static_cast<uchar>((c >> IM_COL32_R_SHIFT) & 0xff)};
}

}  // namespace

CloudPanel::CloudPanel() : view_(std::make_unique<widgets::Viewport3D>()) {}
CloudPanel::~CloudPanel() = default;

void CloudPanel::open_dataset(AppContext& context, size_t dataset_index) {
  generation_ = context.workspace_generation;
  dataset_ = dataset_index;
  current_ = 0;
  request(context);
}

void CloudPanel::step(AppContext& context, int delta) {
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) return;
  const long n = static_cast<long>(context.workspace.datasets[*dataset_].files.size());
  if (n == 0) return;
  current_ = static_cast<size_t>((static_cast<long>(current_) + delta + n) % n);
  request(context);
}

void CloudPanel::request(AppContext& context) {
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  if (current_ >= d.files.size()) return;
  const std::string path = context.workspace.resolve(d.files[current_]).string();
  if (path == requested_) return;
  requested_ = path;
  std::erase_if(abandoned_, [](auto& f) { return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready; });
  if (pending_.valid()) abandoned_.push_back(std::move(pending_));
  pending_ = std::async(std::launch::async, [path] {
    Loaded l{path, {}, {}};
    try {
      l.cloud = cloud::read_cloud(path).cloud;  // PCD, PLY or KITTI .bin
    } catch (const std::exception& e) {
      l.error = e.what();
    }
    return l;
  });
}

void CloudPanel::set_default_camera() {
  // Behind and above the sensor, looking down its x axis (forward, z up): how a technician
  // pictures the scan, rather than VTK's default view along -z.
  widgets::ViewportCamera cam;
  cam.position = {-7.0, -3.5, 5.0};
  cam.focal_point = {5.0, 0.0, 0.0};
  cam.view_up = {0.0, 0.0, 1.0};
  cam.vertical_fov_deg = 45.0;
  view_->set_camera(cam);
}

void CloudPanel::rebuild_scene() {
  view_->clear();
  view_->add_ground_grid(20.0, 1.0);
  view_->add_axes(cv::Matx44d::eye(), 0.5);
  if (!shown_ || shown_->cloud.empty()) return;
  const auto& pts = shown_->cloud.points;
  std::vector<cv::Point3f> xyz;
  std::vector<cv::Vec3b> colours;
  xyz.reserve(pts.size());
  colours.reserve(pts.size());
  // Height colours span the 2nd..98th percentile so one far wall or stray point does not
  // squeeze the ground, stones and stems into one colour.
  std::vector<float> zs;
  zs.reserve(pts.size());
  for (const auto& p : pts)
    if (std::isfinite(p.z)) zs.push_back(p.z);
  if (zs.empty()) return;
  std::sort(zs.begin(), zs.end());
  const float z_lo = zs[zs.size() * 2 / 100], z_hi = zs[zs.size() * 98 / 100];
  for (const auto& p : pts) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    xyz.emplace_back(p.x, p.y, p.z);
    double t = 0;
    switch (static_cast<Colouring>(colouring_)) {
      case Colouring::Height: t = z_hi > z_lo ? (p.z - z_lo) / (z_hi - z_lo) : 0.5; break;
      case Colouring::Ring: t = p.ring / 15.0; break;
      case Colouring::Intensity: t = p.intensity / 255.0; break;
    }
    colours.push_back(bgr_of(widgets::colour_scale(std::clamp(t, 0.0, 1.0))));
  }
  view_->add_points(xyz, colours, point_size_px_);
}

void CloudPanel::draw(AppContext& context) {
  if (generation_ != context.workspace_generation) dataset_.reset(), shown_.reset(), requested_.clear();
  if (!dataset_) open_first_dataset(context);
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) {
    ImGui::TextDisabled("No point-cloud dataset. Drop .pcd files on the window to add LiDAR frames.");
    return;
  }
  if (pending_.valid() && pending_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    Loaded l = pending_.get();
    if (!l.error.empty()) context.log.error(l.error);
    const bool first = !shown_;
    shown_ = std::move(l);
    rebuild_scene();
    if (first) set_default_camera();
  }
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  ImGui::BeginChild("##cloud_side", ImVec2(260 * ImGui::GetFontSize() / 15.0f, 0), true);
  ImGui::TextDisabled("%s (%zu frames)", d.name.c_str(), d.files.size());
  ImGui::Separator();
  if (ImGui::SmallButton(ICON_STEP_BACKWARD)) step(context, -1);
  widgets::item_tooltip("Previous frame (PageUp)");
  ImGui::SameLine();
  ImGui::Text("frame %zu / %zu", current_ + 1, d.files.size());
  ImGui::SameLine();
  if (ImGui::SmallButton(ICON_STEP_FORWARD)) step(context, +1);
  widgets::item_tooltip("Next frame (PageDown)");
  bool changed = widgets::combo("Colour by", colouring_, kColourings, "What the point colour shows (viridis scale)");
  changed |= widgets::slider("Point size", point_size_px_, 1.0f, 8.0f, "Screen pixels per point", "%.0f px");
  if (changed) rebuild_scene();
  if (ImGui::Button("Reset view")) set_default_camera();
  widgets::item_tooltip("Frame the whole cloud again");
  ImGui::Separator();
  if (shown_) {
    if (!shown_->error.empty()) {
      ImGui::TextColored(ImVec4(0.95f, 0.45f, 0.4f, 1), "%s", shown_->error.c_str());
    } else {
      const auto& pts = shown_->cloud.points;
      int rings[16] = {};
      for (const auto& p : pts)
        if (p.ring < 16) ++rings[p.ring];
      ImGui::Text("%zu points", pts.size());
      ImGui::TextDisabled("%s", std::filesystem::path(shown_->path).filename().string().c_str());
      std::vector<double> counts(rings, rings + 16);
      widgets::BarChartOptions bars;
      bars.title = "points per ring";
      widgets::bar_chart("##rings", counts, ImVec2(-1, 140), bars);
    }
  } else {
    ImGui::TextDisabled("reading...");
  }
  ImGui::EndChild();
  ImGui::SameLine();
  view_->draw("##cloud3d", ImVec2(0, 0));
}

}  // namespace furrow::app
