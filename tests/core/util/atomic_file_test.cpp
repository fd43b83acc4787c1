#include "core/io/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/util/error.h"
#include "core/util/progress.h"

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("furrow-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(AtomicFile, ReplacesContentsAndLeavesNoTempFile) {
  const fs::path d = fresh_dir("atomic");
  const fs::path f = d / "a.json";
  furrow::io::write_file_atomic(f, "first");
  furrow::io::write_file_atomic(f, "second, longer");
  EXPECT_EQ(furrow::io::read_file(f), "second, longer");
  int entries = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(d)) ++entries;
  EXPECT_EQ(entries, 1) << "a temporary file was left behind";
}

TEST(AtomicFile, UnwritableTargetThrowsWithThePath) {
  const fs::path d = fresh_dir("atomic-ro");
  fs::create_directories(d / "sub");
  // A directory in the place of the file makes the final rename fail.
  try {
    furrow::io::write_file_atomic(d / "sub", "x");
    FAIL() << "expected furrow::Error";
  } catch (const furrow::Error& e) {
    EXPECT_NE(std::string(e.what()).find("sub"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(d / "sub")) << "the failed save damaged what was there";
}

TEST(AtomicFile, MissingFileReadSaysWhich) {
  try {
    furrow::io::read_file("/nonexistent/furrow.json");
    FAIL();
  } catch (const furrow::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/furrow.json"), std::string::npos);
  }
}

TEST(AtomicFile, ExistingFileKeepsItsMode) {
  const fs::path d = fresh_dir("atomic-mode");
  const fs::path f = d / "calib.yaml";
  furrow::io::write_file_atomic(f, "first");
  fs::permissions(f, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);  // 0640
  furrow::io::write_file_atomic(f, "second");
  EXPECT_EQ(fs::status(f).permissions(), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  fs::permissions(f, fs::perms::owner_all);  // 0700: the exact bits, not the umask's idea
  furrow::io::write_file_atomic(f, "third");
  EXPECT_EQ(fs::status(f).permissions(), fs::perms::owner_all);
  EXPECT_EQ(furrow::io::read_file(f), "third");
}

TEST(AtomicFile, SymlinkStaysALinkAndItsTargetIsReplaced) {
  const fs::path d = fresh_dir("atomic-link");
  fs::create_directories(d / "real");
  fs::create_directories(d / "links");
  furrow::io::write_file_atomic(d / "real" / "workspace.json", "old");
  fs::create_symlink("../real/workspace.json", d / "links" / "workspace.json");  // relative, as users make them
  fs::create_symlink(d / "links" / "workspace.json", d / "chain.json");           // a link to the link
  furrow::io::write_file_atomic(d / "links" / "workspace.json", "new");
  ASSERT_TRUE(fs::is_symlink(d / "links" / "workspace.json")) << "the save replaced the link by a file";
  EXPECT_EQ(fs::read_symlink(d / "links" / "workspace.json"), "../real/workspace.json");
  EXPECT_EQ(furrow::io::read_file(d / "real" / "workspace.json"), "new");
  furrow::io::write_file_atomic(d / "chain.json", "newer");
  EXPECT_TRUE(fs::is_symlink(d / "chain.json"));
  EXPECT_EQ(furrow::io::read_file(d / "real" / "workspace.json"), "newer");
  int in_links = 0;
  for ([[maybe_unused]] auto& e : fs::directory_iterator(d / "links")) ++in_links;
  EXPECT_EQ(in_links, 1) << "a temporary file was left beside the link";
  // A dangling link: the file it names is created, the link kept.
  fs::create_symlink("../real/new.json", d / "links" / "dangling.json");
  furrow::io::write_file_atomic(d / "links" / "dangling.json", "created");
  EXPECT_TRUE(fs::is_symlink(d / "links" / "dangling.json"));
  EXPECT_EQ(furrow::io::read_file(d / "real" / "new.json"), "created");
}

TEST(AtomicFile, SymlinkLoopIsAnError) {
  const fs::path d = fresh_dir("atomic-loop");
  fs::create_symlink(d / "b", d / "a");
  fs::create_symlink(d / "a", d / "b");
  EXPECT_THROW(furrow::io::write_file_atomic(d / "a", "x"), furrow::Error);
}

TEST(AtomicFile, ReadRefusesFilesAboveTheLimit) {
  const fs::path d = fresh_dir("atomic-limit");
  furrow::io::write_file_atomic(d / "big", std::string(11, 'x'));
  EXPECT_EQ(furrow::io::read_file(d / "big", 11).size(), 11u);
  try {
    furrow::io::read_file(d / "big", 10);
    FAIL() << "an 11-byte file was read with a 10-byte limit";
  } catch (const furrow::Error& e) {
    EXPECT_NE(std::string(e.what()).find((d / "big").string()), std::string::npos) << e.what();
  }
}

TEST(Progress, SubRangeMapsIntoParentAndCancelThrows) {
  std::atomic<bool> cancel{false};
  double last = -1;
  furrow::Progress p([&](double f, const std::string&) { last = f; }, &cancel);
  p.sub(0.5, 1.0).report(0.5);
  EXPECT_DOUBLE_EQ(last, 0.75);
  EXPECT_NO_THROW(p.check());
  cancel = true;
  EXPECT_THROW(p.sub(0, 0.1).check(), furrow::Cancelled);
}

}  // namespace
