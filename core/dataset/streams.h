// Captures that are streams: a video file and a V4L2 camera, both through cv::VideoCapture.
// Reading frames in order costs one decode each; a jump in a video seeks first.
#pragma once
#include <chrono>
#include <filesystem>
#include <memory>

#include "core/dataset/capture.h"

namespace cv {
class VideoCapture;
}

namespace furrow::dataset {

class VideoFile : public Capture {
 public:
  // Opens the file; throws unreadable_message("video", file) when OpenCV cannot decode it.
  explicit VideoFile(const std::filesystem::path& file);
  ~VideoFile() override;
  CaptureKind kind() const override { return CaptureKind::Video; }
  // The container's frame count; nullopt when it does not say.
  std::optional<std::int64_t> size() const override;
  // Frame `index` (BGR); timestamp from the container's position. Throws past the last frame.
  Frame read(std::int64_t index) override;
  double fps() const override { return fps_; }
  std::string describe() const override;

 private:
  std::filesystem::path file_;
  std::unique_ptr<cv::VideoCapture> video_;
  std::int64_t count_ = 0;  // <= 0: unknown
  double fps_ = 0;
  std::int64_t next_index_ = 0;  // what read() returns without a seek
};

class Camera : public Capture {
 public:
  // Opens /dev/video<index> through V4L2. Throws when the device is missing or busy.
  explicit Camera(int index);
  ~Camera() override;
  CaptureKind kind() const override { return CaptureKind::Camera; }
  std::optional<std::int64_t> size() const override { return std::nullopt; }
  // The next grab (the index is ignored); timestamp from the steady clock since the camera opened.
  Frame read(std::int64_t index) override;
  double fps() const override { return fps_; }
  std::string describe() const override;
  static std::string device_path(int index);  // "/dev/video<index>"

 private:
  int index_ = 0;
  std::unique_ptr<cv::VideoCapture> video_;
  double fps_ = 0;
  std::int64_t grabs_ = 0;
  std::chrono::steady_clock::time_point opened_;
};

}  // namespace furrow::dataset
