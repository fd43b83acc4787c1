#include "core/io/workspace.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace fs = std::filesystem;
using furrow::io::Dataset;
using furrow::io::DatasetKind;
using furrow::io::Workspace;

namespace {

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("furrow-ws-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x";
}

TEST(Workspace, SaveLoadRoundTripKeepsEverything) {
  const fs::path d = fresh_dir("roundtrip");
  Workspace w = Workspace::create(d);
  w.title = "rig 7";
  Dataset s;
  s.name = "stereo";
  s.kind = DatasetKind::StereoPairs;
  s.files = {"img/left01.png", "img/left02.png"};
  s.right_files = {"img/right01.png", "img/right02.png"};
  s.meta = {{"board", "9x6"}, {"square_size_m", 0.025}};
  w.add_dataset(s);
  furrow::io::ResultItem r;
  r.name = "mono calibration";
  r.kind = furrow::io::ResultKind::Calibration;
  r.file = "results/left.yaml";
  r.summary = {{"rms_px", 0.41}};
  w.add_result(r);
  w.save();
  EXPECT_FALSE(w.dirty());

  const Workspace back = Workspace::load(d);
  EXPECT_EQ(back.title, "rig 7");
  ASSERT_EQ(back.datasets.size(), 1u);
  EXPECT_EQ(back.datasets[0].kind, DatasetKind::StereoPairs);
  EXPECT_EQ(back.datasets[0].right_files[1], "img/right02.png");
  EXPECT_DOUBLE_EQ(back.datasets[0].meta["square_size_m"].get<double>(), 0.025);
  ASSERT_EQ(back.results.size(), 1u);
  EXPECT_EQ(back.results[0].kind, furrow::io::ResultKind::Calibration);
  EXPECT_FALSE(back.results[0].created_utc.empty());
  EXPECT_EQ(back.resolve("img/left01.png"), d / "img/left01.png");
}

TEST(Workspace, CorruptManifestIsReportedAndLeftUntouched) {
  const fs::path d = fresh_dir("corrupt");
  const std::string garbage = "{\"format\": \"furrow-workspace\", \"datasets\": [ oops";
  furrow::io::write_file_atomic(d / "workspace.json", garbage);
  try {
    Workspace::load(d);
    FAIL() << "a corrupt manifest loaded";
  } catch (const furrow::Error& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("workspace.json"), std::string::npos) << e.what();
  }
  EXPECT_EQ(furrow::io::read_file(d / "workspace.json"), garbage);
}

TEST(Workspace, NewerFormatVersionIsRefusedWithAClearMessage) {
  const fs::path d = fresh_dir("newer");
  const std::string newer = R"({"format":"furrow-workspace","format_version":99,"datasets":[],"results":[]})";
  furrow::io::write_file_atomic(d / "workspace.json", newer);
  try {
    Workspace::load(d);
    FAIL();
  } catch (const furrow::Error& e) {
    EXPECT_NE(std::string(e.what()).find("newer Furrow"), std::string::npos) << e.what();
  }
  EXPECT_EQ(furrow::io::read_file(d / "workspace.json"), newer);
}

TEST(Workspace, SaveKeepsABackupAndAutosaveIsRecovered) {
  const fs::path d = fresh_dir("backup");
  Workspace w = Workspace::create(d);
  w.save();
  const std::string first = furrow::io::read_file(d / "workspace.json");
  Dataset ds;
  ds.name = "a";
  w.add_dataset(ds);
  w.save();
  EXPECT_EQ(furrow::io::read_file(d / "workspace.json.bak"), first);

  // A crash after an edit: only the autosave has the new dataset.
  ds.name = "unsaved";
  w.add_dataset(ds);
  sleep(1);  // file times have a coarse resolution on some file systems
  w.autosave();
  bool recovered = false;
  const Workspace back = Workspace::load_recovering(d, &recovered);
  EXPECT_TRUE(recovered);
  EXPECT_TRUE(back.find_dataset("unsaved").has_value());
  EXPECT_TRUE(back.dirty());
  EXPECT_FALSE(Workspace::load(d).find_dataset("unsaved").has_value());
}

TEST(Workspace, AddFilesGroupsStereoPairsCloudsAndVideos) {
  const fs::path d = fresh_dir("add");
  for (const char* n : {"cap/left01.jpg", "cap/left02.jpg", "cap/right01.jpg", "cap/right02.jpg", "mono/a.png",
                        "mono/b.png", "scan/f1.pcd", "run.mp4"})
    touch(d / n);
  Workspace w = Workspace::create(d);
  auto created = w.add_files({d / "cap"});
  ASSERT_EQ(created.size(), 1u);
  EXPECT_EQ(w.datasets[0].kind, DatasetKind::StereoPairs);
  EXPECT_EQ(w.datasets[0].files, (std::vector<std::string>{"cap/left01.jpg", "cap/left02.jpg"}));
  EXPECT_EQ(w.datasets[0].right_files, (std::vector<std::string>{"cap/right01.jpg", "cap/right02.jpg"}));
  created = w.add_files({d / "mono/a.png", d / "mono/b.png", d / "scan/f1.pcd", d / "run.mp4"});
  ASSERT_EQ(created.size(), 3u);
  EXPECT_EQ(w.datasets[1].kind, DatasetKind::Video);
  EXPECT_EQ(w.datasets[2].kind, DatasetKind::ImageSet);
  EXPECT_EQ(w.datasets[3].kind, DatasetKind::CloudFrames);
  EXPECT_THROW(w.add_files({d / "workspace.txt"}), furrow::Error);
}

TEST(Workspace, NamesStayUniqueAndSaveAsRebasesPaths) {
  const fs::path d = fresh_dir("saveas");
  Workspace w = Workspace::create(d / "one");
  Dataset ds;
  ds.name = "set";
  ds.files = {"data/x.png"};
  w.add_dataset(ds);
  w.add_dataset(ds);
  EXPECT_EQ(w.datasets[1].name, "set (2)");
  w.rename_dataset(1, "set");
  EXPECT_EQ(w.datasets[1].name, "set (2)") << "renaming onto a taken name must not create a duplicate";
  const fs::path before = w.resolve(w.datasets[0].files[0]);
  w.save_as(d / "two" / "deeper");
  EXPECT_EQ(w.resolve(w.datasets[0].files[0]), before);
  EXPECT_TRUE(fs::exists(d / "two" / "deeper" / "workspace.json"));
  EXPECT_EQ(Workspace::load(d / "two" / "deeper").resolve(w.datasets[0].files[0]), before);
}

}  // namespace
