// Background jobs: a small worker pool that runs core functions off the UI thread, each with a
// title, a progress fraction, a stage text, a cancel flag and an error message. A job's work
// returns a continuation that pump() runs on the UI thread, which is where results enter the
// workspace (threading rule: workers never touch UI or workspace state).
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/util/progress.h"

namespace furrow::app {

enum class JobState { Queued, Running, Done, Failed, Cancelled };
const char* to_string(JobState state);

struct JobInfo {
  int id = 0;
  std::string title;
  JobState state = JobState::Queued;
  double progress = 0;   // 0..1
  std::string stage;     // what it is doing now
  std::string error;     // full message when Failed
  double elapsed_s = 0;
};

class JobRunner {
 public:
  // Work runs on a worker thread and returns what to do on the UI thread with its result
  // (may be empty). Throwing furrow::Error marks the job Failed with that message.
  using UiContinuation = std::function<void()>;
  using Work = std::function<UiContinuation(const Progress&)>;
  using FailureSink = std::function<void(const std::string& title, const std::string& message)>;

  explicit JobRunner(int workers = 2);
  ~JobRunner();  // cancels what is left and joins the workers
  JobRunner(const JobRunner&) = delete;
  JobRunner& operator=(const JobRunner&) = delete;

  int submit(std::string title, Work work);
  void cancel(int id);
  // UI thread: runs finished jobs' continuations; reports failures to the sink. Returns how many ran.
  int pump();
  void set_failure_sink(FailureSink sink) { failure_sink_ = std::move(sink); }
  std::vector<JobInfo> snapshot() const;
  size_t active_count() const;
  // Removes finished jobs from the list the jobs panel shows.
  void clear_finished();
  // For tests and the CLI: waits until no job is queued or running (or the timeout passes).
  bool wait_idle(std::chrono::milliseconds timeout);

 private:
  struct Job {
    JobInfo info;
    Work work;
    UiContinuation continuation;
    std::atomic<bool> cancel{false};
    std::chrono::steady_clock::time_point start;
    bool continuation_pending = false;
  };
  void worker_loop();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::vector<std::shared_ptr<Job>> jobs_;  // every job, in submission order
  std::vector<std::thread> workers_;
  FailureSink failure_sink_;
  int next_id_ = 1;
  int running_ = 0;
  bool stopping_ = false;
};

}  // namespace furrow::app
