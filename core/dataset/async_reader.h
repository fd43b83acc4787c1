// Reads a capture on its own thread so a UI never waits for a PNG decode, a video seek or a
// camera grab: the capture is opened there (a video or camera open can take a while) and the
// latest request wins, so scrubbing a frame slider does not queue up stale decodes. While no one
// waits it reads the frame after the last one asked for (not from a camera), so playback finds
// its next frame decoded.
#pragma once
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/dataset/capture.h"
#include "core/dataset/workspace_capture.h"

namespace furrow::dataset {

class AsyncReader {
 public:
  // A frame, or why it is missing (the reader's furrow::Error text).
  struct Result : Frame {
    std::string error;
  };

  AsyncReader();
  ~AsyncReader();  // stops and joins the reader thread (closes the camera)
  AsyncReader(const AsyncReader&) = delete;
  AsyncReader& operator=(const AsyncReader&) = delete;

  // Replaces the source; the reader opens it on its thread.
  void open(const CaptureSpec& spec);
  void close();
  // Asks for frame `index` (ignored by a camera, which delivers its next grab).
  void request(std::int64_t index);
  // The newest frame read, once.
  std::optional<Result> poll();
  // Blocks up to timeout_ms for the pending request (headless rendering shows the first frame).
  std::optional<Result> wait(int timeout_ms);
  bool busy() const;
  // Frames in the source; -1 for a camera, an unknown count or while opening.
  int frame_count() const;
  double fps() const;           // the video's or camera's frame rate (0 = unknown)
  std::string status() const;   // why the source did not open, or "opening..."; empty when fine
  std::int64_t prefetched_index() const;  // the frame read ahead, or -1
  const CaptureSpec& spec() const { return spec_; }

 private:
  void run();

  CaptureSpec spec_;  // UI thread copy
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::thread thread_;
  bool stopping_ = false;
  bool reopen_ = false;
  CaptureSpec pending_spec_;
  std::optional<std::int64_t> pending_index_;
  bool working_ = false;
  std::optional<Result> ready_;
  int frame_count_ = -1;
  double fps_ = 0;
  std::string status_;
  std::int64_t prefetched_index_ = -1;
  std::unique_ptr<Capture> capture_;  // reader thread only
  std::optional<Result> prefetched_;  // reader thread only: the frame after the last request
};

}  // namespace furrow::dataset
