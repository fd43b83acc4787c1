// File browser: extension filter, folders first, navigation by double-click and Up, choosing a file.
#include "widgets/file_browser.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/ui_harness.h"

namespace furrow::widgets {
namespace {

namespace fs = std::filesystem;

fs::path make_tree() {
  const fs::path root = fs::path(test::output_dir()) / "browser_tree";
  fs::remove_all(root);
  fs::create_directories(root / "captures");
  for (const char* f : {"b.JPG", "a.png", "notes.txt", ".hidden.png", "captures/left01.png"}) std::ofstream(root / f) << "x";
  return root;
}

TEST(FileBrowser, FiltersByExtensionFoldersFirst) {
  const fs::path root = make_tree();
  FileBrowser b(root, {{".png", ".jpg"}});
  ASSERT_EQ(b.entries().size(), 3u);
  EXPECT_EQ(b.entries()[0].name, "captures");
  EXPECT_TRUE(b.entries()[0].is_directory);
  EXPECT_EQ(b.entries()[1].name, "a.png");
  EXPECT_EQ(b.entries()[2].name, "b.JPG");  // case-insensitive extension match
  b.set_directory(root / "does-not-exist");
  EXPECT_FALSE(b.error().empty());
}

TEST(FileBrowser, DoubleClickNavigatesAndChooses) {
  const fs::path root = make_tree();
  test::ImGuiHarness h({520, 360});
  FileBrowser b(root, {{".png"}});
  bool chosen = false;
  const auto body = [&] {
    test::begin_fullscreen_window("w", ImVec2(8, 8));
    chosen |= b.draw("files", ImVec2(0, 0));
    ImGui::End();
  };
  auto double_click_row = [&](size_t i) {
    const ImVec2 p((b.row_min(i).x + b.row_max(i).x) * 0.5f, (b.row_min(i).y + b.row_max(i).y) * 0.5f);
    h.click(p, body);
    h.mouse_button(0, true);  // second click within the double-click time
    h.frame(body);
    h.mouse_button(0, false);
    h.frame(body);
  };
  h.frames(2, body);
  ASSERT_EQ(b.entries()[0].name, "captures");
  double_click_row(0);
  EXPECT_EQ(b.directory(), fs::weakly_canonical(root / "captures"));
  ASSERT_EQ(b.entries().size(), 1u);
  h.wait(0.5, body);  // ImGui 1.86 ignores a double-click right after the previous one
  double_click_row(0);
  EXPECT_TRUE(chosen);
  EXPECT_EQ(b.chosen(), fs::weakly_canonical(root / "captures") / "left01.png");
  b.up();
  EXPECT_EQ(b.directory(), fs::weakly_canonical(root));
}

}  // namespace
}  // namespace furrow::widgets
