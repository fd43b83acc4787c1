#include "app/shell/job_runner.h"

#include <gtest/gtest.h>

#include <thread>

#include "core/util/error.h"

using furrow::app::JobInfo;
using furrow::app::JobRunner;
using furrow::app::JobState;
using namespace std::chrono_literals;

namespace {

JobInfo info_of(const JobRunner& r, int id) {
  for (const JobInfo& j : r.snapshot())
    if (j.id == id) return j;
  return {};
}

TEST(JobRunner, ResultIsHandedToTheUiThreadByPump) {
  JobRunner runner(2);
  const auto ui_thread = std::this_thread::get_id();
  std::thread::id worker_thread, continuation_thread;
  int result = 0;
  const int id = runner.submit("sum", [&](const furrow::Progress& p) -> JobRunner::UiContinuation {
    worker_thread = std::this_thread::get_id();
    int sum = 0;
    for (int i = 1; i <= 100; ++i) {
      sum += i;
      p.report(i / 100.0, "adding");
    }
    return [&, sum] {
      continuation_thread = std::this_thread::get_id();
      result = sum;
    };
  });
  ASSERT_TRUE(runner.wait_idle(5s));
  EXPECT_EQ(result, 0) << "the continuation must wait for pump() on the UI thread";
  EXPECT_EQ(runner.pump(), 1);
  EXPECT_EQ(result, 5050);
  EXPECT_NE(worker_thread, ui_thread);
  EXPECT_EQ(continuation_thread, ui_thread);
  const JobInfo j = info_of(runner, id);
  EXPECT_EQ(j.state, JobState::Done);
  EXPECT_DOUBLE_EQ(j.progress, 1.0);
  EXPECT_EQ(j.stage, "adding");
}

TEST(JobRunner, CancelStopsARunningJobAndReportsCancelled) {
  JobRunner runner(1);
  std::atomic<bool> started{false};
  std::atomic<int> steps{0};
  const int id = runner.submit("long", [&](const furrow::Progress& p) -> JobRunner::UiContinuation {
    started = true;
    for (int i = 0; i < 100000; ++i) {
      p.check();
      ++steps;
      std::this_thread::sleep_for(1ms);
    }
    return [] { FAIL() << "a cancelled job's continuation ran"; };
  });
  while (!started) std::this_thread::sleep_for(1ms);
  std::this_thread::sleep_for(20ms);
  runner.cancel(id);
  ASSERT_TRUE(runner.wait_idle(5s));
  runner.pump();
  EXPECT_EQ(info_of(runner, id).state, JobState::Cancelled);
  EXPECT_LT(steps.load(), 100000);
}

TEST(JobRunner, FailureCarriesTheFullMessageToTheSink) {
  JobRunner runner(1);
  std::string seen;
  runner.set_failure_sink([&](const std::string& title, const std::string& msg) { seen = title + ": " + msg; });
  const int id = runner.submit("detect", [](const furrow::Progress&) -> JobRunner::UiContinuation {
    throw furrow::Error("found 6x9 inner corners, expected 9x6: swap rows and columns?");
  });
  ASSERT_TRUE(runner.wait_idle(5s));
  runner.pump();
  EXPECT_EQ(info_of(runner, id).state, JobState::Failed);
  EXPECT_EQ(seen, "detect: found 6x9 inner corners, expected 9x6: swap rows and columns?");
}

TEST(JobRunner, QueuedJobCanBeCancelledBeforeItStarts) {
  JobRunner runner(1);
  std::atomic<bool> release{false};
  runner.submit("blocker", [&](const furrow::Progress&) -> JobRunner::UiContinuation {
    while (!release) std::this_thread::sleep_for(1ms);
    return {};
  });
  bool ran = false;
  const int queued = runner.submit("queued", [&](const furrow::Progress&) -> JobRunner::UiContinuation {
    ran = true;
    return {};
  });
  runner.cancel(queued);
  release = true;
  ASSERT_TRUE(runner.wait_idle(5s));
  EXPECT_FALSE(ran);
  EXPECT_EQ(info_of(runner, queued).state, JobState::Cancelled);
  runner.clear_finished();
  EXPECT_TRUE(runner.snapshot().empty());
}

}  // namespace
