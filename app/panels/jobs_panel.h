// Jobs panel: running and finished background jobs with progress, cancel and errors.
#pragma once
#include "app/shell/panel.h"
#include "app/shell/icons.h"

namespace furrow::app {

class JobsPanel : public Panel {
 public:
  std::string name() const override { return "Jobs"; }
  const char* icon() const override { return ICON_TASKS; }
  Region region() const override { return Region::Bottom; }
  void draw(AppContext& context) override;
};

}  // namespace furrow::app
