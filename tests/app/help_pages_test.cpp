// F1 help: every registered panel has its user-guide page, and F1 in the shell names the page of
// the panel in front (headless, so nothing is launched).
#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "app/panels/panel_registry.h"
#include "app/shell/headless.h"
#include "app/shell/help_pages.h"
#include "app/shell/shell.h"

namespace fs = std::filesystem;
using namespace furrow::app;

namespace {

const fs::path kSourcePages = fs::path(FURROW_ASSET_DIR).parent_path() / "docs" / "panels";

TEST(HelpPages, SlugIsLowerCaseWithHyphens) {
  EXPECT_EQ(help_page_slug("Point clouds"), "point-clouds");
  EXPECT_EQ(help_page_slug("Calibration"), "calibration");
}

TEST(HelpPages, FirstFolderThatHasThePageWins) {
  const fs::path dir = fs::temp_directory_path() / ("furrow-help-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  fs::create_directories(dir / "c");
  std::ofstream(dir / "b" / "stereo.md") << "# Stereo\n";
  std::ofstream(dir / "c" / "stereo.md") << "# Stereo\n";
  EXPECT_EQ(find_help_page("Stereo", {dir / "a", dir / "b", dir / "c"}), dir / "b" / "stereo.md");
  EXPECT_TRUE(find_help_page("Images", {dir / "a", dir / "b", dir / "c"}).empty());
  fs::remove_all(dir);
}

TEST(HelpPages, EveryRegisteredPanelHasAPageInDocsPanels) {
  for (const auto& panel : make_panels())
    EXPECT_FALSE(find_help_page(panel->name(), {kSourcePages}).empty())
        << "panel '" << panel->name() << "' has no page " << (kSourcePages / (help_page_slug(panel->name()) + ".md"));
}

TEST(HelpPages, F1NamesThePageOfThePanelInFront) {
  const fs::path dir = fs::temp_directory_path() / ("furrow-help-shell-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  setenv("XDG_DATA_HOME", (dir / "data").c_str(), 1);
  HeadlessWorkbench bench(800, 500, dir / "settings.json");
  ASSERT_TRUE(bench.shell().open_demo(/*simulate=*/false));
  ASSERT_TRUE(bench.shell().focus("Stereo"));
  bench.render(2);
  ImGuiIO& io = bench.io();
  io.KeysDown[290] = true;  // GLFW_KEY_F1
  bench.render(1);
  io.KeysDown[290] = false;
  bench.render(1);
  const std::string text = bench.shell().context().log.last().text;
  EXPECT_NE(text.find("help: opening "), std::string::npos) << text;
  EXPECT_NE(text.find("stereo.md"), std::string::npos) << text;
  fs::remove_all(dir);
}

}  // namespace
