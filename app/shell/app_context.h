// What every panel sees each frame: the open workspace, the job runner, the log, the settings
// and the current selection. The Shell owns it; panels never keep pointers into it across frames
// except through `workspace_generation`, which changes whenever another workspace is opened.
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "app/shell/job_runner.h"
#include "app/shell/log.h"
#include "app/shell/settings.h"
#include "core/io/workspace.h"

namespace furrow::app {

struct AppContext {
  io::Workspace workspace;
  JobRunner jobs{2};
  Log log;
  Settings settings;
  std::optional<size_t> selected_dataset;
  std::optional<size_t> selected_result;
  int workspace_generation = 0;  // bumped on open/new: panels drop what they cached
  std::string focus_request;     // a panel name to bring to the front on the next frame
  bool headless = false;         // rendering for a screenshot or a test: no autosave
  // Opens a dataset in the first panel that can show it and focuses that panel (set by the Shell).
  std::function<bool(size_t dataset_index)> open_dataset;
};

}  // namespace furrow::app
