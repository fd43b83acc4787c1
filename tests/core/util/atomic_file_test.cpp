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
