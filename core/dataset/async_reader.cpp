#include "core/dataset/async_reader.h"

#include <chrono>

#include "core/util/error.h"

namespace furrow::dataset {

namespace {
int count_of(const CaptureSpec& s) {
  if (s.kind == CaptureSpec::Kind::Images || s.kind == CaptureSpec::Kind::StereoPairs ||
      s.kind == CaptureSpec::Kind::ImageCloudPairs)
    return static_cast<int>(s.images.size());
  if (s.kind == CaptureSpec::Kind::CloudFrames) return static_cast<int>(s.clouds.size());
  return -1;
}
bool opens_instantly(const CaptureSpec& s) { return count_of(s) >= 0 || s.kind == CaptureSpec::Kind::None; }
}  // namespace

// The thread starts in the body, after every member it reads is constructed.
AsyncReader::AsyncReader() { thread_ = std::thread([this] { run(); }); }

AsyncReader::~AsyncReader() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void AsyncReader::open(const CaptureSpec& spec) {
  spec_ = spec;
  std::lock_guard lock(mutex_);
  pending_spec_ = spec;
  reopen_ = true;
  pending_index_.reset();
  ready_.reset();
  frame_count_ = count_of(spec);
  fps_ = 0;
  status_ = opens_instantly(spec) ? "" : "opening...";
  wake_.notify_all();
}

void AsyncReader::close() { open(CaptureSpec{}); }

void AsyncReader::request(std::int64_t index) {
  std::lock_guard lock(mutex_);
  pending_index_ = index;
  wake_.notify_all();
}

std::optional<AsyncReader::Result> AsyncReader::poll() {
  std::lock_guard lock(mutex_);
  std::optional<Result> f = std::move(ready_);
  ready_.reset();
  return f;
}

std::optional<AsyncReader::Result> AsyncReader::wait(int timeout_ms) {
  std::unique_lock lock(mutex_);
  done_.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                 [this] { return ready_.has_value() || (!working_ && !pending_index_ && !reopen_); });
  std::optional<Result> f = std::move(ready_);
  ready_.reset();
  return f;
}

bool AsyncReader::busy() const {
  std::lock_guard lock(mutex_);
  return working_ || pending_index_.has_value() || reopen_;
}

int AsyncReader::frame_count() const {
  std::lock_guard lock(mutex_);
  return frame_count_;
}

double AsyncReader::fps() const {
  std::lock_guard lock(mutex_);
  return fps_;
}

std::string AsyncReader::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

std::int64_t AsyncReader::prefetched_index() const {
  std::lock_guard lock(mutex_);
  return prefetched_index_;
}

void AsyncReader::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stopping_ || reopen_ || pending_index_.has_value(); });
    if (stopping_) break;
    working_ = true;
    if (reopen_) {
      reopen_ = false;
      const CaptureSpec spec = pending_spec_;
      lock.unlock();
      std::unique_ptr<Capture> capture;
      std::string status;
      int count = count_of(spec);
      double fps = 0;
      if (spec.kind != CaptureSpec::Kind::None) {
        try {
          capture = open_capture(spec);
          const std::optional<std::int64_t> n = capture->size();
          count = n ? static_cast<int>(*n) : -1;
          fps = capture->fps();
        } catch (const std::exception& e) {
          status = e.what();
        }
      }
      lock.lock();
      prefetched_.reset();
      prefetched_index_ = -1;
      capture_ = std::move(capture);
      frame_count_ = count;
      fps_ = fps;
      status_ = status;
      if (reopen_) {  // replaced again meanwhile
        working_ = false;
        continue;
      }
    }
    if (pending_index_) {
      const std::int64_t index = *pending_index_;
      pending_index_.reset();
      Capture* capture = capture_.get();
      const std::string status = status_;
      lock.unlock();
      std::optional<Result> r;
      if (prefetched_ && prefetched_->index == index) {
        r = std::move(prefetched_);
      } else if (capture) {
        r.emplace();
        try {
          static_cast<Frame&>(*r) = capture->read(index);
        } catch (const std::exception& e) {
          r->index = index;
          r->error = e.what();
        }
      } else if (!status.empty()) {
        r.emplace();
        r->index = index;
        r->error = status;
      }
      prefetched_.reset();
      lock.lock();
      prefetched_index_ = -1;
      if (!reopen_ && r) ready_ = std::move(r);
      // Read ahead while nobody waits: the requested frame is out, so busy() says false meanwhile.
      const bool ahead = capture && capture->kind() != CaptureKind::Camera && !reopen_ && !stopping_ && !pending_index_ &&
                         (frame_count_ < 0 || index + 1 < frame_count_);
      if (ahead) {
        working_ = false;
        done_.notify_all();
        lock.unlock();
        Result next;
        try {
          static_cast<Frame&>(next) = capture->read(index + 1);
        } catch (const std::exception& e) {
          next.error = e.what();
        }
        next.index = index + 1;
        lock.lock();
        if (!reopen_) {
          prefetched_ = std::move(next);
          prefetched_index_ = index + 1;
        }
        continue;
      }
    }
    working_ = false;
    done_.notify_all();
  }
  capture_.reset();
}

}  // namespace furrow::dataset
