// Job progress row: title, progress bar with percentage (or an indeterminate sweep), current stage,
// elapsed time and a Cancel button. Immediate-mode: the caller owns the job state.
// Threading: UI thread only; read the job's fraction/stage from whatever the job runner publishes.
#pragma once
#include <imgui.h>

#include <cmath>

namespace furrow::widgets {

struct JobProgressView {
  const char* title = "";          // job name, e.g. "Mono calibration (13 views)"
  double fraction = 0.0;           // 0..1; negative = unknown (indeterminate bar)
  const char* stage = nullptr;     // current step, e.g. "detecting corners 5/13"
  double elapsed_s = NAN;          // shown when finite
  bool cancellable = true;         // show the Cancel button
  bool cancel_requested = false;   // grey out the button and show "cancelling..."
};

// Returns true in the frame the Cancel button is clicked. `id` must be unique per job.
bool job_progress(const char* id, const JobProgressView& job, float width = 0.0f);

}  // namespace furrow::widgets
