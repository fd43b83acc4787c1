// Log panel: everything the session reported, errors with their full message.
#pragma once
#include <string>

#include "app/shell/icons.h"
#include "app/shell/panel.h"

namespace furrow::app {

class LogPanel : public Panel {
 public:
  std::string name() const override { return "Log"; }
  const char* icon() const override { return ICON_LIST; }
  Region region() const override { return Region::Bottom; }
  void draw(AppContext& context) override;

 private:
  bool show_info_ = true;
  size_t last_count_ = 0;
};

}  // namespace furrow::app
