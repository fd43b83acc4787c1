#include "app/panels/images_panel.h"

#include <imgui.h>

#include <filesystem>

namespace furrow::app {

bool ImagesPanel::can_open(const io::Dataset& d) const {
  return d.kind == io::DatasetKind::ImageSet || d.kind == io::DatasetKind::StereoPairs || d.kind == io::DatasetKind::MaskSet;
}

void ImagesPanel::open_dataset(AppContext& context, size_t dataset_index) {
  generation_ = context.workspace_generation;
  dataset_ = dataset_index;
  current_ = 0;
}

void ImagesPanel::step(AppContext& context, int delta) {
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) return;
  const size_t n = context.workspace.datasets[*dataset_].files.size();
  if (n == 0) return;
  current_ = static_cast<size_t>((static_cast<long>(current_) + delta + static_cast<long>(n)) % static_cast<long>(n));
}

void ImagesPanel::draw(AppContext& context) {
  if (generation_ != context.workspace_generation) dataset_.reset();
  if (!dataset_) {
    for (size_t i = 0; i < context.workspace.datasets.size(); ++i)
      if (can_open(context.workspace.datasets[i])) {
        open_dataset(context, i);
        break;
      }
  }
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) {
    ImGui::TextDisabled("No image dataset. Add images with File > Add files or drop them on the window.");
    return;
  }
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  ImGui::Text("%s  (%zu images)", d.name.c_str(), d.files.size());
  ImGui::BeginChild("##files", ImVec2(260, 0), true);
  for (size_t i = 0; i < d.files.size(); ++i) {
    const std::string label = std::filesystem::path(d.files[i]).filename().string();
    if (ImGui::Selectable(label.c_str(), i == current_)) current_ = i;
  }
  ImGui::EndChild();
}

}  // namespace furrow::app
