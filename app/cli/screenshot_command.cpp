// `furrow screenshot --panel NAME --out FILE.png [--workspace DIR] [--dataset NAME] [--size WxH]` and `--list`:
// renders the workbench with that panel in front (or `--alone`: the panel by itself) through
// EGL, with no X server. Used by tests and by the docs' screenshots.
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli/command.h"
#include "app/panels/panel_registry.h"
#include "app/shell/headless.h"
#include "app/shell/shell.h"
#include "core/util/error.h"

namespace furrow::app {

namespace {

struct ScreenshotOptions {
  std::string panel;
  std::string out;
  std::string workspace;   // empty: the demo workspace
  std::string dataset;     // empty: the panel's own first choice
  std::string size = "1280x800";
  bool list = false;
  bool alone = false;
  float scale = 1.0f;
  int frames = 4;
};

void parse_size(const std::string& s, int& w, int& h) {
  char x = 0;
  if (std::sscanf(s.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w < 64 || h < 64 || w > 8192 || h > 8192)
    throw Error("--size " + s + ": expected WIDTHxHEIGHT, e.g. 1280x800 (64..8192)");
}

void run_screenshot(const ScreenshotOptions& o) {
  if (o.list) {
    for (const auto& p : make_panels()) std::cout << p->name() << "\n";
    return;
  }
  require(!o.panel.empty(), "screenshot needs --panel NAME (furrow screenshot --list shows the names)");
  require(!o.out.empty(), "screenshot needs --out FILE.png");
  int w = 0, h = 0;
  parse_size(o.size, w, h);
  // Screenshots never touch the user's own layout: settings live in a throwaway file.
  const std::filesystem::path settings = std::filesystem::temp_directory_path() /
                                         ("furrow-screenshot-settings-" + std::to_string(::getpid()) + ".json");
  HeadlessWorkbench bench(w, h, settings, o.scale);
  Shell& shell = bench.shell();
  require(shell.find_panel(o.panel) != nullptr,
          "no panel named '" + o.panel + "' (furrow screenshot --list shows the names)");
  const bool opened = o.workspace.empty() ? shell.open_demo() : shell.open_workspace(o.workspace);
  if (!opened) throw Error(shell.context().log.last().text);
  shell.focus(o.panel);
  cv::Mat image = bench.render(o.frames, o.alone ? o.panel : std::string());
  // Let background work (demo data, a panel's first computation) finish and show its result;
  // a finished job may start another (new data lets a panel compute), hence a few rounds.
  const auto settle = [&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(45);
    // Round 0 always runs: a job that ends between the last frame and this check has its result
    // waiting for the next frame's pump, which active_count() does not see.
    for (int round = 0; round < 6 && (round == 0 || shell.context().jobs.active_count() > 0); ++round) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      shell.context().jobs.wait_idle(left);
      image = bench.render(o.frames, o.alone ? o.panel : std::string());
    }
  };
  settle();
  if (!o.dataset.empty()) {
    // After the settling: the demo's simulated datasets exist only once their job has finished.
    const io::Workspace& ws = shell.context().workspace;
    const auto it = std::find_if(ws.datasets.begin(), ws.datasets.end(), [&](const io::Dataset& d) { return d.name == o.dataset; });
    require(it != ws.datasets.end() || shell.context().jobs.active_count() == 0,
            "--dataset '" + o.dataset + "': not in the workspace yet, its data is still being written (a slow machine? try again)");
    require(it != ws.datasets.end(), "--dataset '" + o.dataset + "': the workspace has no dataset of that name");
    const size_t index = static_cast<size_t>(it - ws.datasets.begin());
    Panel* panel = shell.find_panel(o.panel);  // checked above; panels live as long as the shell
    require(panel->can_open(ws, ws.datasets[index]), "--dataset '" + o.dataset + "': the " + o.panel + " panel cannot show it");
    panel->open_dataset(shell.context(), index);
    settle();
  }
  std::error_code ec;
  std::filesystem::remove(settings, ec);
  if (!cv::imwrite(o.out, image)) throw Error("cannot write " + o.out);
  std::cout << "wrote " << o.out << " (" << w << "x" << h << ", panel " << o.panel
            << (o.dataset.empty() ? std::string() : ", dataset " + o.dataset) << ")\n";
}

}  // namespace

void add_screenshot_command(CLI::App& root, CommandContext& context) {
  auto* cmd = root.add_subcommand("screenshot", "Render a panel to a PNG without any display (EGL)");
  auto o = std::make_shared<ScreenshotOptions>();
  cmd->add_option("--panel", o->panel, "Panel to show (see --list)");
  cmd->add_option("--out", o->out, "PNG file to write");
  cmd->add_option("--workspace", o->workspace, "Workspace folder (default: the demo workspace)");
  cmd->add_option("--dataset", o->dataset, "Open this dataset (by name) in the panel first (default: the panel's first)");
  cmd->add_option("--size", o->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--scale", o->scale, "UI scale (HiDPI)")->check(CLI::Range(0.5f, 4.0f));
  cmd->add_option("--frames", o->frames, "Frames to render before the capture")->check(CLI::Range(2, 100));
  cmd->add_flag("--alone", o->alone, "The panel by itself, filling the image, without the rest of the shell");
  cmd->add_flag("--list", o->list, "Print the registered panel names, one a line");
  cmd->callback([o, &context] {
    run_screenshot(*o);
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
