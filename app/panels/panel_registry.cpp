#include "app/panels/panel_registry.h"

#include "app/panels/cloud_panel.h"
#include "app/panels/images_panel.h"
#include "app/panels/jobs_panel.h"
#include "app/panels/log_panel.h"
#include "app/panels/workspace_panel.h"

namespace furrow::app {

std::vector<std::unique_ptr<Panel>> make_panels() {
  std::vector<std::unique_ptr<Panel>> panels;
  panels.push_back(std::make_unique<WorkspacePanel>());
  panels.push_back(std::make_unique<ImagesPanel>());
  panels.push_back(std::make_unique<CloudPanel>());
  panels.push_back(std::make_unique<JobsPanel>());
  panels.push_back(std::make_unique<LogPanel>());
  return panels;
}

}  // namespace furrow::app
