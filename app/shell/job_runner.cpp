#include "app/shell/job_runner.h"

#include <algorithm>

namespace furrow::app {

const char* to_string(JobState state) {
  switch (state) {
    case JobState::Queued: return "queued";
    case JobState::Running: return "running";
    case JobState::Done: return "done";
    case JobState::Failed: return "failed";
    case JobState::Cancelled: return "cancelled";
  }
  return "?";
}

JobRunner::JobRunner(int workers) {
  for (int i = 0; i < std::max(1, workers); ++i) workers_.emplace_back([this] { worker_loop(); });
}

JobRunner::~JobRunner() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    for (auto& j : jobs_) j->cancel = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

int JobRunner::submit(std::string title, Work work) {
  auto job = std::make_shared<Job>();
  {
    std::lock_guard lock(mutex_);
    job->info.id = next_id_++;
    job->info.title = std::move(title);
    job->work = std::move(work);
    jobs_.push_back(job);
    queue_.push_back(job);
  }
  wake_.notify_one();
  return job->info.id;
}

void JobRunner::cancel(int id) {
  std::lock_guard lock(mutex_);
  for (auto& j : jobs_) {
    if (j->info.id != id) continue;
    j->cancel = true;
    if (j->info.state == JobState::Queued) {
      j->info.state = JobState::Cancelled;
      queue_.erase(std::remove(queue_.begin(), queue_.end(), j), queue_.end());
      idle_.notify_all();
    }
  }
}

void JobRunner::worker_loop() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = queue_.front();
      queue_.pop_front();
      job->info.state = JobState::Running;
      job->start = std::chrono::steady_clock::now();
      ++running_;
    }
    Progress progress(
        [this, job](double f, const std::string& stage) {
          std::lock_guard lock(mutex_);
          job->info.progress = std::clamp(f, 0.0, 1.0);
          if (!stage.empty()) job->info.stage = stage;
        },
        &job->cancel);
    JobState final_state = JobState::Done;
    std::string error;
    UiContinuation continuation;
    try {
      continuation = job->work(progress);
      if (job->cancel) final_state = JobState::Cancelled;
    } catch (const Cancelled&) {
      final_state = JobState::Cancelled;
    } catch (const std::exception& e) {
      final_state = JobState::Failed;
      error = e.what();
    } catch (...) {
      final_state = JobState::Failed;
      error = "unknown error";
    }
    {
      std::lock_guard lock(mutex_);
      job->info.state = final_state;
      job->info.error = error;
      job->info.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - job->start).count();
      if (final_state == JobState::Done) job->info.progress = 1.0;
      job->continuation = std::move(continuation);
      job->continuation_pending = (final_state == JobState::Done && job->continuation) || final_state == JobState::Failed;
      job->work = nullptr;  // free captured inputs early
      --running_;
    }
    idle_.notify_all();
  }
}

int JobRunner::pump() {
  std::vector<std::shared_ptr<Job>> ready;
  {
    std::lock_guard lock(mutex_);
    for (auto& j : jobs_)
      if (j->continuation_pending) {
        j->continuation_pending = false;
        ready.push_back(j);
      }
  }
  int ran = 0;
  for (auto& j : ready) {
    if (j->info.state == JobState::Failed) {
      if (failure_sink_) failure_sink_(j->info.title, j->info.error);
      continue;
    }
    if (j->continuation) {
      try {
        j->continuation();
      } catch (const std::exception& e) {
        std::lock_guard lock(mutex_);
        j->info.state = JobState::Failed;
        j->info.error = e.what();
        if (failure_sink_) failure_sink_(j->info.title, j->info.error);
      }
      j->continuation = nullptr;
      ++ran;
    }
  }
  return ran;
}

std::vector<JobInfo> JobRunner::snapshot() const {
  std::lock_guard lock(mutex_);
  std::vector<JobInfo> out;
  const auto now = std::chrono::steady_clock::now();
  for (const auto& j : jobs_) {
    JobInfo info = j->info;
    if (info.state == JobState::Running) info.elapsed_s = std::chrono::duration<double>(now - j->start).count();
    out.push_back(info);
  }
  return out;
}

size_t JobRunner::active_count() const {
  std::lock_guard lock(mutex_);
  return static_cast<size_t>(running_) + queue_.size();
}

void JobRunner::clear_finished() {
  std::lock_guard lock(mutex_);
  jobs_.erase(std::remove_if(jobs_.begin(), jobs_.end(),
                             [](const auto& j) {
                               return !j->continuation_pending &&
                                      (j->info.state == JobState::Done || j->info.state == JobState::Failed ||
                                       j->info.state == JobState::Cancelled);
                             }),
              jobs_.end());
}

bool JobRunner::wait_idle(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return idle_.wait_for(lock, timeout, [&] { return queue_.empty() && running_ == 0; });
}

}  // namespace furrow::app
