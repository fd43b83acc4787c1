// A workspace save killed with SIGKILL at random moments leaves workspace.json holding either the
// previous or the new manifest, never a mix or a truncated file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

#include "core/io/atomic_file.h"
#include "core/io/workspace.h"

namespace fs = std::filesystem;
using furrow::io::Workspace;

namespace {

// About 400 kB of manifest, so a save takes long enough (dump, write, fsync) to be killed inside it.
Workspace big_workspace(const fs::path& root, int version) {
  Workspace w = Workspace::create(root);
  w.title = "version " + std::to_string(version);
  for (int d = 0; d < 8; ++d) {
    furrow::io::Dataset ds;
    ds.name = "set " + std::to_string(d);
    for (int i = 0; i < 1000; ++i)
      ds.files.push_back("captures/v" + std::to_string(version) + "/row" + std::to_string(d) + "/img" + std::to_string(i) + ".png");
    w.datasets.push_back(std::move(ds));
  }
  return w;
}

std::string manifest_text(const Workspace& w) { return w.to_json().dump(2) + "\n"; }

TEST(AtomicSaveKill, SigkillDuringSavesLeavesTheOldOrTheNewManifest) {
  const fs::path root = fs::temp_directory_path() / ("furrow-kill-" + std::to_string(::getpid()));
  fs::remove_all(root);
  Workspace first = big_workspace(root, 0);
  first.save();
  std::string previous = manifest_text(first);
  ASSERT_EQ(furrow::io::read_file(root / "workspace.json"), previous);
  ASSERT_GT(previous.size(), 256u << 10) << "the manifest is too small to be caught mid-write";

  // How long one save takes here, to spread the kills over the save and the moments around it.
  const auto t0 = std::chrono::steady_clock::now();
  big_workspace(root, 0).save();
  const auto save_us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count();

  // Each round the child reports over a pipe: 'S' when it starts, 'D' after every finished save.
  // The parent waits for 0, 1 or 2 finished saves, then kills after a random part of a save's
  // duration: with 0 the kill lands before or inside the first save (old or new manifest), with
  // 1-2 inside a later save that rewrites the new manifest (which must stay whole).
  std::mt19937 rng(20261214);  // fixed seed: the same schedule on every run
  std::uniform_int_distribution<int> saves_before(0, 2);
  std::uniform_int_distribution<long> delay_us(0, std::max<long>(save_us, 1000));
  int saw_new = 0, saw_old = 0;
  const int kRounds = 30;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(6);
  for (int round = 1; round <= kRounds && std::chrono::steady_clock::now() < deadline; ++round) {
    const Workspace next = big_workspace(root, round);  // built before fork: the child only saves
    const std::string expected_new = manifest_text(next);
    int report[2];
    ASSERT_EQ(::pipe(report), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(report[0]);
      // Saves until killed; exits on its own after 10 s if the parent is gone.
      const auto stop = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      Workspace w = next;
      if (::write(report[1], "S", 1) != 1) ::_exit(3);
      while (std::chrono::steady_clock::now() < stop) {
        try {
          w.save();
        } catch (...) {
          ::_exit(2);
        }
        if (::write(report[1], "D", 1) != 1) ::_exit(3);
      }
      ::_exit(0);
    }
    ::close(report[1]);
    const int wanted_saves = saves_before(rng);
    int started = 0, finished = 0;
    char c = 0;
    while ((started == 0 || finished < wanted_saves) && ::read(report[0], &c, 1) == 1) (c == 'S' ? started : finished)++;
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ::kill(child, SIGKILL);
    ::close(report[0]);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the child ended before the kill (status " << status << ")";

    const std::string now = furrow::io::read_file(root / "workspace.json");
    const bool is_old = now == previous, is_new = now == expected_new;
    ASSERT_TRUE(is_old || is_new) << "round " << round << ": workspace.json is neither the previous nor the new manifest ("
                                  << now.size() << " bytes)";
    EXPECT_NO_THROW(Workspace::load(root)) << "round " << round;
    (is_new ? saw_new : saw_old)++;
    previous = now;
  }
  // On a loaded machine (or under ASan) the time bound may cut the rounds short; 10 still show it.
  RecordProperty("rounds_old_new_save_us",
                 std::to_string(saw_old) + " " + std::to_string(saw_new) + " " + std::to_string(save_us));
  EXPECT_GE(saw_new + saw_old, 10) << "the time bound cut the rounds short";
  // Both outcomes occur, so the kills did land before and after the rename, not all on one side.
  EXPECT_GT(saw_new, 0);
  EXPECT_GT(saw_old, 0);
  fs::remove_all(root);
}

}  // namespace
