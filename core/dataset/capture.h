// The one interface every kind of capture is read through (image sets, stereo pairs, image +
// mask sets, videos, V4L2 cameras, point-cloud frames, image + cloud pairs): how many frames
// (or unbounded), frame i with its timestamp and ground truth where the capture has one.
// Readers throw furrow::Error with the messages of core/dataset/formats.h, naming the file.
#pragma once
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "core/cloud/point_cloud.h"

namespace furrow::dataset {

enum class CaptureKind { Images, StereoPairs, ImagesWithMasks, Video, Camera, CloudFrames, ImageCloudPairs };
std::string to_string(CaptureKind kind);  // "images", "stereo pairs", ...

struct Frame {
  std::int64_t index = 0;          // 0-based; a camera counts its grabs
  std::string name;                // file stem, or "frame N" for videos and cameras
  double timestamp_s = std::numeric_limits<double>::quiet_NaN();  // from the capture's start; NaN when unknown
  std::filesystem::path source;    // the (left) image or cloud file; empty for videos and cameras
  std::filesystem::path right_source;  // StereoPairs: the right image file
  cv::Mat image;                   // CV_8UC3 BGR: the image, the left image of a pair; empty for cloud frames
  cv::Mat right;                   // StereoPairs: CV_8UC3 BGR right image, same size as `image`
  cv::Mat truth;                   // ImagesWithMasks: class mask (CV_8U, 255 = class) or empty when this frame has none
  std::optional<cloud::PointCloud> cloud;  // CloudFrames, ImageCloudPairs
};

class Capture {
 public:
  virtual ~Capture() = default;
  virtual CaptureKind kind() const = 0;
  // Frames in the capture; nullopt when unbounded (a camera) or unknown (a stream without a count).
  virtual std::optional<std::int64_t> size() const = 0;
  // Frame `index` (0 <= index < size). A camera ignores the index and delivers its next grab.
  virtual Frame read(std::int64_t index) = 0;
  // Frames per second of a video or camera; 0 when unknown or not a stream.
  virtual double fps() const { return 0; }
  // One line for the UI and the log, e.g. "12 images in /data/run3/images".
  virtual std::string describe() const = 0;
};

// Throws furrow::Error("frame N is out of range ...") unless 0 <= index < size.
void check_index(std::int64_t index, std::int64_t size, const std::string& what);
// For captures of two file lists paired by order (stereo, image + cloud): throws when there is no
// pair or the counts differ, e.g. "13 left images but 12 right images in <where>: ...".
void check_paired(size_t first, size_t second, const std::string& first_what, const std::string& second_what,
                  const std::string& where);
// A frame about to be read from `file`: index, name (the stem) and source filled in.
Frame file_frame(std::int64_t index, const std::filesystem::path& file);

}  // namespace furrow::dataset
