#include "app/panels/workspace_panel.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <filesystem>
#include <thread>

#include "core/util/spawn.h"

namespace furrow::app {

namespace {

const char* dataset_icon(io::DatasetKind kind) {
  switch (kind) {
    case io::DatasetKind::ImageSet: return ICON_PICTURE;
    case io::DatasetKind::StereoPairs: return ICON_CAMERA;
    case io::DatasetKind::CloudFrames: return ICON_CLOUD;
    case io::DatasetKind::Video: return ICON_VIDEO;
    case io::DatasetKind::MaskSet: return ICON_LEAF;
  }
  return ICON_FILE;
}

const char* dataset_kind_label(io::DatasetKind kind) {
  switch (kind) {
    case io::DatasetKind::ImageSet: return "image set";
    case io::DatasetKind::StereoPairs: return "stereo pairs";
    case io::DatasetKind::CloudFrames: return "point-cloud frames";
    case io::DatasetKind::Video: return "video";
    case io::DatasetKind::MaskSet: return "ground-truth masks";
  }
  return "";
}

// Opens the folder in the desktop's file manager without blocking the UI thread. The folder is
// xdg-open's one argument, never shell text: a workspace path like "Bob's captures" or
// "x'; rm -rf ~; '" opens (or fails to open) that folder and runs nothing. The path is made absolute
// so that it can never be read as an option ("-x") or a URL ("https:...").
void reveal(const std::filesystem::path& path, Log& log) {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(std::filesystem::is_directory(path, ec) ? path : path.parent_path(), ec);
  if (dir.empty()) {
    log.error("cannot reveal " + path.string() + ": " + ec.message());
    return;
  }
  log.info("revealing " + dir.string());
  std::thread([dir] {
    try {
      [[maybe_unused]] const int rc = run_program({"xdg-open", dir.string()});
    } catch (const std::exception&) {
      // No file manager here: revealing is a convenience, the log line above names the folder.
    }
  }).detach();
}

}  // namespace

void WorkspacePanel::draw(AppContext& context) {
  io::Workspace& w = context.workspace;
  ImGui::TextUnformatted(w.title.c_str());
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", w.root().string().c_str());
  ImGui::TextDisabled("%s", w.root().string().c_str());
  ImGui::Separator();

  std::optional<size_t> remove_dataset, remove_result;
  ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  if (ImGui::TreeNodeEx("Datasets", ImGuiTreeNodeFlags_SpanAvailWidth, "Datasets (%zu)", w.datasets.size())) {
    if (w.datasets.empty()) ImGui::TextDisabled("Drop images, .pcd clouds or videos here");
    for (size_t i = 0; i < w.datasets.size(); ++i) {
      const io::Dataset& d = w.datasets[i];
      ImGui::PushID(static_cast<int>(i));
      ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_SpanAvailWidth;
      if (context.selected_dataset == i) flags |= ImGuiTreeNodeFlags_Selected;
      const bool node_open = ImGui::TreeNodeEx("##d", flags, "%s  %s", dataset_icon(d.kind), d.name.c_str());
      if (ImGui::IsItemClicked() && !ImGui::IsItemToggledOpen()) {
        context.selected_dataset = i;
        context.selected_result.reset();
        if (context.open_dataset) context.open_dataset(i);
      }
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s, %zu files%s", dataset_kind_label(d.kind), d.files.size(),
                          d.kind == io::DatasetKind::StereoPairs ? " (left) + right" : "");
      if (ImGui::BeginPopupContextItem("##ctx")) {
        if (ImGui::MenuItem(ICON_EXTERNAL "  Open")) {
          if (context.open_dataset) context.open_dataset(i);
        }
        if (ImGui::MenuItem(ICON_PENCIL "  Rename...")) {
          rename_dataset_ = true;
          rename_index_ = i;
          rename_buffer_ = d.name;
          open_rename_ = true;
        }
        if (ImGui::MenuItem(ICON_FOLDER "  Reveal on disk") && !d.files.empty()) reveal(w.resolve(d.files.front()), context.log);
        ImGui::Separator();
        if (ImGui::MenuItem(ICON_TRASH "  Remove from workspace")) remove_dataset = i;
        ImGui::EndPopup();
      }
      if (node_open) {
        const size_t shown = std::min<size_t>(d.files.size(), 200);
        for (size_t f = 0; f < shown; ++f) {
          const std::string label = std::filesystem::path(d.files[f]).filename().string() +
                                    (d.kind == io::DatasetKind::StereoPairs && f < d.right_files.size()
                                         ? "  |  " + std::filesystem::path(d.right_files[f]).filename().string()
                                         : std::string());
          ImGui::BulletText("%s", label.c_str());
        }
        if (d.files.size() > shown) ImGui::TextDisabled("... %zu more", d.files.size() - shown);
        ImGui::TreePop();
      }
      ImGui::PopID();
    }
    ImGui::TreePop();
  }
  ImGui::SetNextItemOpen(true, ImGuiCond_Once);
  if (ImGui::TreeNodeEx("Results", ImGuiTreeNodeFlags_SpanAvailWidth, "Results (%zu)", w.results.size())) {
    if (w.results.empty()) ImGui::TextDisabled("Calibrations, presets and evaluations appear here");
    for (size_t i = 0; i < w.results.size(); ++i) {
      const io::ResultItem& r = w.results[i];
      ImGui::PushID(1000000 + static_cast<int>(i));
      const bool selected = context.selected_result == i;
      if (ImGui::Selectable((std::string(ICON_CHECK "  ") + r.name).c_str(), selected)) {
        context.selected_result = i;
        context.selected_dataset.reset();
      }
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s\n%s\n%s\n%s", io::to_string(r.kind).c_str(), r.file.c_str(), r.created_utc.c_str(),
                          r.summary.dump(1).c_str());
      if (ImGui::BeginPopupContextItem("##ctx")) {
        if (ImGui::MenuItem(ICON_PENCIL "  Rename...")) {
          rename_dataset_ = false;
          rename_index_ = i;
          rename_buffer_ = r.name;
          open_rename_ = true;
        }
        if (ImGui::MenuItem(ICON_FOLDER "  Reveal on disk")) reveal(w.resolve(r.file), context.log);
        ImGui::Separator();
        if (ImGui::MenuItem(ICON_TRASH "  Remove from workspace")) remove_result = i;
        ImGui::EndPopup();
      }
      ImGui::PopID();
    }
    ImGui::TreePop();
  }
  if (remove_dataset) {
    context.log.info("removed dataset '" + w.datasets[*remove_dataset].name + "' (its files stay on disk)");
    w.remove_dataset(*remove_dataset);
    context.selected_dataset.reset();
  }
  if (remove_result) {
    context.log.info("removed result '" + w.results[*remove_result].name + "' (its file stays on disk)");
    w.remove_result(*remove_result);
    context.selected_result.reset();
  }
  draw_rename_popup(context);
}

void WorkspacePanel::draw_rename_popup(AppContext& context) {
  if (open_rename_) {
    ImGui::OpenPopup("Rename");
    open_rename_ = false;
  }
  if (!ImGui::BeginPopup("Rename")) return;
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  const bool enter = ImGui::InputText("##name", &rename_buffer_, ImGuiInputTextFlags_EnterReturnsTrue);
  if (enter || ImGui::Button("Rename")) {
    try {
      if (rename_dataset_)
        context.workspace.rename_dataset(rename_index_, rename_buffer_);
      else
        context.workspace.rename_result(rename_index_, rename_buffer_);
    } catch (const std::exception& e) {
      context.log.error(e.what());
    }
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

}  // namespace furrow::app
