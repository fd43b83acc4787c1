// Workspace panel: the datasets and results of the open workspace as a tree. Selecting an item
// opens it in the panel that handles it; right-click to rename, remove or reveal it on disk.
#pragma once
#include <string>

#include "app/shell/icons.h"
#include "app/shell/panel.h"

namespace furrow::app {

class WorkspacePanel : public Panel {
 public:
  std::string name() const override { return "Workspace"; }
  const char* icon() const override { return ICON_FOLDER_OPEN; }
  Region region() const override { return Region::Left; }
  void draw(AppContext& context) override;

 private:
  void draw_rename_popup(AppContext& context);
  // Pending rename: which item, and the edit buffer.
  bool rename_dataset_ = true;
  size_t rename_index_ = 0;
  std::string rename_buffer_;
  bool open_rename_ = false;
};

}  // namespace furrow::app
