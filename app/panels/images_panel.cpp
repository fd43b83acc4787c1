#include "app/panels/images_panel.h"

#include <imgui.h>

#include <filesystem>

namespace furrow::app {

namespace {

std::string describe(const cv::Mat& m) {
  const char* depth = m.depth() == CV_8U ? "8-bit" : m.depth() == CV_16U ? "16-bit" : m.depth() == CV_32F ? "float" : "other";
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + ", " + std::to_string(m.channels()) + " ch, " + depth;
}

}  // namespace

ImagesPanel::ImagesPanel()
    : left_view_(std::make_unique<widgets::ImageView>()), right_view_(std::make_unique<widgets::ImageView>()) {}

bool ImagesPanel::can_open(const io::Workspace&, const io::Dataset& d) const {
  return d.kind == io::DatasetKind::ImageSet || d.kind == io::DatasetKind::StereoPairs || d.kind == io::DatasetKind::MaskSet;
}

void ImagesPanel::open_dataset(AppContext& context, size_t dataset_index) {
  generation_ = context.workspace_generation;
  dataset_ = dataset_index;
  current_ = 0;
  request_current(context);
}

void ImagesPanel::request_current(AppContext& context) {
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) return;
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  if (current_ >= d.files.size()) return;
  left_loader_.request(context.workspace.resolve(d.files[current_]), d.kind == io::DatasetKind::MaskSet);
  if (d.kind == io::DatasetKind::StereoPairs && current_ < d.right_files.size())
    right_loader_.request(context.workspace.resolve(d.right_files[current_]));
}

void ImagesPanel::step(AppContext& context, int delta) {
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) return;
  const size_t n = context.workspace.datasets[*dataset_].files.size();
  if (n == 0) return;
  current_ = static_cast<size_t>((static_cast<long>(current_) + delta + static_cast<long>(n)) % static_cast<long>(n));
  scroll_to_current_ = true;
  request_current(context);
}

void ImagesPanel::draw(AppContext& context) {
  if (generation_ != context.workspace_generation) dataset_.reset();
  if (!dataset_) open_first_dataset(context);
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) {
    ImGui::TextDisabled("No image dataset. Add images with File > Add files (Ctrl+I) or drop them on the window.");
    return;
  }
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  const bool stereo = d.kind == io::DatasetKind::StereoPairs;
  for (AsyncImage* loader : {&left_loader_, &right_loader_}) {
    if (auto loaded = loader->poll()) {
      widgets::ImageView& view = loader == &left_loader_ ? *left_view_ : *right_view_;
      std::string& info = loader == &left_loader_ ? left_info_ : right_info_;
      if (loaded->image.empty()) {
        view.clear_image();
        info = loaded->error;
        context.log.error(loaded->error);
      } else {
        view.set_image(loaded->image);
        info = describe(loaded->image);
      }
    }
  }

  const float list_w = 230 * ImGui::GetIO().FontGlobalScale * (ImGui::GetFontSize() / 15.0f);
  ImGui::BeginChild("##files", ImVec2(list_w, 0), true);
  ImGui::TextDisabled("%s (%zu)", d.name.c_str(), d.files.size());
  ImGui::Separator();
  for (size_t i = 0; i < d.files.size(); ++i) {
    const std::string label = std::filesystem::path(d.files[i]).filename().string() + "##" + std::to_string(i);
    if (ImGui::Selectable(label.c_str(), i == current_)) {
      current_ = i;
      request_current(context);
    }
    if (i == current_ && scroll_to_current_) {
      ImGui::SetScrollHereY();
      scroll_to_current_ = false;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", context.workspace.resolve(d.files[i]).string().c_str());
  }
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginGroup();
  ImGui::Text("%s  %zu / %zu", ICON_PICTURE, current_ + 1, d.files.size());
  ImGui::SameLine();
  if (ImGui::SmallButton(ICON_STEP_BACKWARD)) step(context, -1);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Previous image (PageUp)");
  ImGui::SameLine();
  if (ImGui::SmallButton(ICON_STEP_FORWARD)) step(context, +1);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Next image (PageDown)");
  ImGui::SameLine();
  ImGui::TextDisabled("%s%s%s", left_info_.c_str(), stereo ? "  |  right: " : "", stereo ? right_info_.c_str() : "");
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (stereo) {
    const float w = (avail.x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
    left_view_->draw("##left", ImVec2(w, avail.y));
    ImGui::SameLine();
    right_view_->draw("##right", ImVec2(w, avail.y));
  } else {
    left_view_->draw("##image", ImVec2(avail.x, avail.y));
  }
  ImGui::EndGroup();
}

}  // namespace furrow::app
