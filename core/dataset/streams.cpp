#include "core/dataset/streams.h"

#include <cmath>
#include <system_error>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "core/dataset/formats.h"
#include "core/util/error.h"

namespace furrow::dataset {

namespace fs = std::filesystem;

namespace {
// Grey or BGRA streams become BGR, like the image readers' output.
void to_bgr(cv::Mat& m) {
  if (m.channels() == 1) cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
  else if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
}
}  // namespace

VideoFile::VideoFile(const fs::path& file) : file_(file), video_(std::make_unique<cv::VideoCapture>()) {
  std::error_code ec;
  require(fs::is_regular_file(file, ec), unreadable_message("video", file) + " (no such file)");
  // FFmpeg reads every container of video_extensions(). Letting OpenCV probe all its backends on
  // a file FFmpeg refuses only adds GStreamer's device scan (and its leaks) to the same answer.
  const int backend = cv::videoio_registry::hasBackend(cv::CAP_FFMPEG) ? cv::CAP_FFMPEG : cv::CAP_ANY;
  require(video_->open(file.string(), backend),
          unreadable_message("video", file) + " (OpenCV VideoCapture cannot decode it: unknown format?)");
  const double count = video_->get(cv::CAP_PROP_FRAME_COUNT);
  count_ = std::isfinite(count) && count > 0 && count < 1e12 ? static_cast<std::int64_t>(count) : 0;
  const double fps = video_->get(cv::CAP_PROP_FPS);
  fps_ = std::isfinite(fps) && fps > 0 && fps < 1e4 ? fps : 0;
}

VideoFile::~VideoFile() = default;

std::optional<std::int64_t> VideoFile::size() const {
  if (count_ > 0) return count_;
  return std::nullopt;
}

Frame VideoFile::read(std::int64_t index) {
  require(index >= 0, "frame " + std::to_string(index) + " is out of range in video " + file_.string());
  if (count_ > 0) check_index(index, count_, "video " + file_.string());
  if (index != next_index_) video_->set(cv::CAP_PROP_POS_FRAMES, static_cast<double>(index));
  Frame f;
  f.index = index;
  f.name = "frame " + std::to_string(index);
  const double pos_ms = video_->get(cv::CAP_PROP_POS_MSEC);
  require(video_->read(f.image) && !f.image.empty(), "no frame " + std::to_string(index) + " in video " + file_.string() +
                                                         " (the file ends early or is damaged there)");
  next_index_ = index + 1;
  to_bgr(f.image);
  if (fps_ > 0) f.timestamp_s = static_cast<double>(index) / fps_;
  else if (std::isfinite(pos_ms) && pos_ms >= 0) f.timestamp_s = pos_ms / 1000.0;
  return f;
}

std::string VideoFile::describe() const {
  return "video " + file_.string() + (count_ > 0 ? " (" + std::to_string(count_) + " frames)" : std::string());
}

std::string Camera::device_path(int index) { return "/dev/video" + std::to_string(index); }

Camera::Camera(int index) : index_(index), video_(std::make_unique<cv::VideoCapture>()) {
  const std::string dev = device_path(index);
  std::error_code ec;
  require(index >= 0 && fs::exists(dev, ec), "no camera: " + dev + " does not exist (plug in a V4L2 camera or pick another index)");
  require(video_->open(index, cv::CAP_V4L2), "cannot open camera " + dev + " (busy, or no permission: is the user in the 'video' group?)");
  const double fps = video_->get(cv::CAP_PROP_FPS);
  fps_ = std::isfinite(fps) && fps > 0 && fps < 1e4 ? fps : 0;
  opened_ = std::chrono::steady_clock::now();
}

Camera::~Camera() = default;

Frame Camera::read(std::int64_t) {
  Frame f;
  f.index = grabs_;
  f.name = "camera frame " + std::to_string(grabs_);
  require(video_->read(f.image) && !f.image.empty(), "camera " + device_path(index_) + " delivered no frame (unplugged?)");
  f.timestamp_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
  to_bgr(f.image);
  ++grabs_;
  return f;
}

std::string Camera::describe() const { return "camera " + device_path(index_); }

}  // namespace furrow::dataset
