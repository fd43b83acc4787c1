#include "app/panels/segmentation_source.h"

#include <algorithm>
#include <chrono>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/seg/metrics.h"

namespace furrow::app {

namespace fs = std::filesystem;

namespace {

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff";
}

// Image files of a folder by stem (no throw: a missing folder is just "no masks").
std::map<std::string, fs::path> images_by_stem(const fs::path& dir) {
  std::map<std::string, fs::path> out;
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && is_image_file(e.path())) out[e.path().stem().string()] = e.path();
  return out;
}

fs::path meta_path(const io::Workspace& w, const io::Dataset& d, const char* key) {
  if (!d.meta.is_object() || !d.meta.contains(key) || !d.meta[key].is_string()) return {};
  return w.resolve(d.meta[key].get<std::string>());
}

fs::path sibling_dir(const io::Workspace& w, const io::Dataset& d, const char* name) {
  if (d.files.empty()) return {};
  const fs::path parent = w.resolve(d.files.front()).parent_path();
  const fs::path candidate = parent.parent_path() / name;
  std::error_code ec;
  if (candidate != parent && fs::is_directory(candidate, ec)) return candidate;
  return {};
}

}  // namespace

fs::path find_masks_dir(const io::Workspace& workspace, const io::Dataset& dataset) {
  if (dataset.kind == io::DatasetKind::MaskSet) return dataset.files.empty() ? fs::path() : workspace.resolve(dataset.files.front()).parent_path();
  std::error_code ec;
  if (fs::path p = meta_path(workspace, dataset, "masks"); !p.empty() && fs::is_directory(p, ec)) return p;
  return sibling_dir(workspace, dataset, "masks");
}

bool is_segmentation_dataset(const io::Workspace& workspace, const io::Dataset& dataset) {
  switch (dataset.kind) {
    case io::DatasetKind::Video:
      return !dataset.files.empty();
    case io::DatasetKind::ImageSet:
      return !dataset.files.empty() && !find_masks_dir(workspace, dataset).empty();
    case io::DatasetKind::MaskSet: {
      std::error_code ec;
      fs::path images = meta_path(workspace, dataset, "images");
      if (images.empty() || !fs::is_directory(images, ec)) images = sibling_dir(workspace, dataset, "images");
      return !dataset.files.empty() && !images.empty();
    }
    default:
      return false;
  }
}

SegSourceSpec make_source_spec(const io::Workspace& workspace, const io::Dataset& d) {
  SegSourceSpec s;
  s.truth = meta_path(workspace, d, "truth");
  if (s.truth.empty() && !d.files.empty()) {
    // farm-scene layout: DIR/images/NNN.png beside DIR/truth.yaml
    const fs::path guess = workspace.resolve(d.files.front()).parent_path().parent_path() / "truth.yaml";
    std::error_code ec;
    if (fs::is_regular_file(guess, ec)) s.truth = guess;
  }
  if (d.meta.is_object() && d.meta.contains("factor") && d.meta["factor"].is_string()) s.factor = d.meta["factor"].get<std::string>();
  if (d.meta.is_object() && d.meta.contains("positive") && d.meta["positive"].is_number_integer())
    s.mask_positive = d.meta["positive"].get<int>() == 0 ? 0 : 255;
  if (d.kind == io::DatasetKind::Video) {
    s.kind = SegSourceSpec::Kind::Video;
    if (!d.files.empty()) s.video = workspace.resolve(d.files.front());
    return s;
  }
  s.kind = SegSourceSpec::Kind::Images;
  if (d.kind == io::DatasetKind::MaskSet) {
    fs::path images_dir = meta_path(workspace, d, "images");
    std::error_code ec;
    if (images_dir.empty() || !fs::is_directory(images_dir, ec)) images_dir = sibling_dir(workspace, d, "images");
    const auto images = images_by_stem(images_dir);
    for (const std::string& f : d.files) {
      const fs::path m = workspace.resolve(f);
      auto it = images.find(m.stem().string());
      if (it == images.end()) continue;
      s.images.push_back(it->second);
      s.masks.push_back(m);
      ++s.masks_found;
    }
    return s;
  }
  const auto masks = images_by_stem(find_masks_dir(workspace, d));
  for (const std::string& f : d.files) {
    const fs::path p = workspace.resolve(f);
    s.images.push_back(p);
    auto it = masks.find(p.stem().string());
    s.masks.push_back(it == masks.end() ? fs::path() : it->second);
    if (it != masks.end()) ++s.masks_found;
  }
  return s;
}

struct FrameReader::Capture {
  cv::VideoCapture video;
  int next_index = 0;  // the index the next read() returns (videos: to avoid a seek per frame)
};

// The thread starts in the body, after every member it reads is constructed.
FrameReader::FrameReader() { thread_ = std::thread([this] { run(); }); }

FrameReader::~FrameReader() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void FrameReader::open(const SegSourceSpec& spec) {
  spec_ = spec;
  std::lock_guard lock(mutex_);
  pending_spec_ = spec;
  reopen_ = true;
  pending_index_.reset();
  ready_.reset();
  frame_count_ = spec.kind == SegSourceSpec::Kind::Images ? static_cast<int>(spec.images.size()) : -1;
  fps_ = 0;
  status_ = spec.kind == SegSourceSpec::Kind::Images ? "" : "opening...";
  wake_.notify_all();
}

void FrameReader::close() { open(SegSourceSpec{}); }

void FrameReader::request(int index) {
  std::lock_guard lock(mutex_);
  pending_index_ = index;
  wake_.notify_all();
}

std::optional<FrameReader::Frame> FrameReader::poll() {
  std::lock_guard lock(mutex_);
  std::optional<Frame> f = std::move(ready_);
  ready_.reset();
  return f;
}

std::optional<FrameReader::Frame> FrameReader::wait(int timeout_ms) {
  std::unique_lock lock(mutex_);
  done_.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                 [this] { return ready_.has_value() || (!working_ && !pending_index_ && !reopen_); });
  std::optional<Frame> f = std::move(ready_);
  ready_.reset();
  return f;
}

bool FrameReader::busy() const {
  std::lock_guard lock(mutex_);
  return working_ || pending_index_.has_value() || reopen_;
}

int FrameReader::frame_count() const {
  std::lock_guard lock(mutex_);
  return frame_count_;
}

double FrameReader::video_fps() const {
  std::lock_guard lock(mutex_);
  return fps_;
}

std::string FrameReader::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void FrameReader::run() {
  SegSourceSpec spec;  // the reader thread's copy
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stopping_ || reopen_ || pending_index_.has_value(); });
    if (stopping_) break;
    working_ = true;
    if (reopen_) {
      reopen_ = false;
      spec = pending_spec_;
      lock.unlock();
      auto capture = std::make_unique<Capture>();
      std::string status;
      int count = spec.kind == SegSourceSpec::Kind::Images ? static_cast<int>(spec.images.size()) : -1;
      double fps = 0;
      if (spec.kind == SegSourceSpec::Kind::Video) {
        if (!capture->video.open(spec.video.string()))
          status = "cannot open video " + spec.video.string() + " (OpenCV VideoCapture failed: unknown format?)";
        else {
          count = static_cast<int>(capture->video.get(cv::CAP_PROP_FRAME_COUNT));
          fps = capture->video.get(cv::CAP_PROP_FPS);
        }
      } else if (spec.kind == SegSourceSpec::Kind::Camera) {
        const std::string dev = "/dev/video" + std::to_string(spec.camera_index);
        std::error_code ec;
        if (!fs::exists(dev, ec))
          status = "no camera: " + dev + " does not exist (plug in a V4L2 camera or pick another index)";
        else if (!capture->video.open(spec.camera_index, cv::CAP_V4L2))
          status = "cannot open camera " + dev + " (busy, or no permission: is the user in the 'video' group?)";
        else
          fps = capture->video.get(cv::CAP_PROP_FPS);
      }
      lock.lock();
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
      const int index = *pending_index_;
      pending_index_.reset();
      lock.unlock();
      Frame f = spec.kind == SegSourceSpec::Kind::None ? Frame{} : read_frame(spec, index);
      lock.lock();
      if (!reopen_ && spec.kind != SegSourceSpec::Kind::None) ready_ = std::move(f);
    }
    working_ = false;
    done_.notify_all();
  }
  capture_.reset();
}

FrameReader::Frame FrameReader::read_frame(const SegSourceSpec& spec, int index) {
  // Reader thread only (capture_ belongs to it).
  Frame f;
  f.index = index;
  if (spec.kind == SegSourceSpec::Kind::Images) {
    if (index < 0 || index >= static_cast<int>(spec.images.size())) {
      f.error = "frame " + std::to_string(index) + " is out of range";
      return f;
    }
    const fs::path& p = spec.images[static_cast<size_t>(index)];
    f.name = p.stem().string();
    f.bgr = cv::imread(p.string(), cv::IMREAD_COLOR);
    if (f.bgr.empty()) {
      f.error = "cannot read image " + p.string();
      return f;
    }
    const fs::path& m = spec.masks[static_cast<size_t>(index)];
    if (!m.empty()) {
      const cv::Mat raw = cv::imread(m.string(), cv::IMREAD_GRAYSCALE);
      if (raw.empty())
        f.error = "cannot read mask " + m.string();
      else if (raw.size() != f.bgr.size())
        f.error = "mask " + m.filename().string() + " is " + std::to_string(raw.cols) + "x" + std::to_string(raw.rows) +
                  " but its image is " + std::to_string(f.bgr.cols) + "x" + std::to_string(f.bgr.rows);
      else
        f.truth = seg::class_mask(raw, spec.mask_positive);
    }
    return f;
  }
  if (!capture_ || !capture_->video.isOpened()) {
    std::lock_guard lock(mutex_);
    f.error = status_.empty() ? "source is not open" : status_;
    return f;
  }
  cv::VideoCapture& v = capture_->video;
  if (spec.kind == SegSourceSpec::Kind::Video) {
    if (index != capture_->next_index) v.set(cv::CAP_PROP_POS_FRAMES, index);
    f.name = "frame " + std::to_string(index);
  } else {
    f.index = capture_->next_index;
    f.name = "camera frame " + std::to_string(f.index);
  }
  if (!v.read(f.bgr) || f.bgr.empty()) {
    f.error = spec.kind == SegSourceSpec::Kind::Video ? "no frame " + std::to_string(index) + " in the video" : "the camera delivered no frame";
    f.bgr.release();
    return f;
  }
  capture_->next_index = f.index + 1;
  if (f.bgr.channels() == 1) cv::cvtColor(f.bgr, f.bgr, cv::COLOR_GRAY2BGR);
  return f;
}

}  // namespace furrow::app
