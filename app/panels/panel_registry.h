// The one place panels are registered: make_panels() lists every panel of the workbench.
#pragma once
#include <memory>
#include <vector>

#include "app/shell/panel.h"

namespace furrow::app {

std::vector<std::unique_ptr<Panel>> make_panels();

}  // namespace furrow::app
