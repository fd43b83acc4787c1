// A panel of the workbench: a class with a name and a draw method, registered in one place
// (app/panels/panel_registry.cpp), opened and closed from the View menu. The shell owns the
// window and its placement; draw() fills its contents.
#pragma once
#include <string>

#include "app/shell/app_context.h"

namespace furrow::app {

// Where the shell places a panel: the image-sized work area gets the most room.
enum class Region { Left, Center, Bottom };

class Panel {
 public:
  virtual ~Panel() = default;
  virtual std::string name() const = 0;           // unique; used by View menu, settings, screenshots
  virtual const char* icon() const { return ""; } // a Font Awesome glyph (app/shell/icons.h)
  virtual Region region() const { return Region::Center; }
  virtual bool open_by_default() const { return true; }
  virtual void draw(AppContext& context) = 0;
  // Workspace selection: can this panel show the dataset, and show it.
  virtual bool can_open(const io::Workspace& /*workspace*/, const io::Dataset&) const { return false; }
  virtual void open_dataset(AppContext&, size_t /*dataset_index*/) {}
  // Opens the first dataset of the workspace this panel can show (a panel drawn before the user
  // picked anything shows real data). Returns whether one was opened.
  bool open_first_dataset(AppContext& context) {
    for (size_t i = 0; i < context.workspace.datasets.size(); ++i)
      if (can_open(context.workspace, context.workspace.datasets[i])) {
        open_dataset(context, i);
        return true;
      }
    return false;
  }
  // Next/previous item (image, frame) on PageDown/PageUp or Alt+Right/Left.
  virtual void step(AppContext&, int /*delta*/) {}
};

}  // namespace furrow::app
