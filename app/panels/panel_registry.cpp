#include "app/panels/panel_registry.h"

#include "app/panels/calibration_panel.h"
#include "app/panels/camera_lidar_panel.h"
#include "app/panels/cloud_panel.h"
#include "app/panels/features_panel.h"
#include "app/panels/images_panel.h"
#include "app/panels/jobs_panel.h"
#include "app/panels/log_panel.h"
#include "app/panels/segmentation_panel.h"
#include "app/panels/stereo_panel.h"
#include "app/panels/workspace_panel.h"

namespace furrow::app {

std::vector<std::unique_ptr<Panel>> make_panels() {
  std::vector<std::unique_ptr<Panel>> panels;
  panels.push_back(std::make_unique<WorkspacePanel>());
  // Specialised panels come before Images: each claims only the datasets it is made for.
  panels.push_back(std::make_unique<CameraLidarPanel>());  // before Calibration: it claims image + cloud pairs
  panels.push_back(std::make_unique<CalibrationPanel>());
  panels.push_back(std::make_unique<StereoPanel>());
  panels.push_back(std::make_unique<SegmentationPanel>());
  panels.push_back(std::make_unique<FeaturesPanel>());
  panels.push_back(std::make_unique<ImagesPanel>());
  panels.push_back(std::make_unique<CloudPanel>());
  panels.push_back(std::make_unique<JobsPanel>());
  panels.push_back(std::make_unique<LogPanel>());
  return panels;
}

}  // namespace furrow::app
