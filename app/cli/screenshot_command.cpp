// `furrow screenshot --panel NAME --out FILE.png [--workspace DIR] [--size WxH]` and `--list`.
#include <iostream>

#include "app/cli/command.h"
#include "core/util/error.h"

namespace furrow::app {

void add_screenshot_command(CLI::App& root, CommandContext& context) {
  auto* cmd = root.add_subcommand("screenshot", "Render a panel to a PNG without any display (EGL)");
  (void)cmd;
  (void)context;
}

}  // namespace furrow::app
