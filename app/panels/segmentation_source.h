// Frames for the Segmentation panel from an image folder (with ground-truth masks matched by
// file stem), a video file or a V4L2 camera (cv::VideoCapture), decoded on a reader thread so
// the UI never waits for a PNG decode or a camera grab. The latest request wins: scrubbing the
// frame slider does not queue up stale decodes.
#pragma once
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "core/io/workspace.h"

namespace furrow::app {

// What a segmentation dataset holds, resolved to absolute paths.
struct SegSourceSpec {
  enum class Kind { None, Images, Video, Camera } kind = Kind::None;
  std::vector<std::filesystem::path> images;  // Images: the frames, in order
  std::vector<std::filesystem::path> masks;   // Images: ground truth per frame (empty path = none)
  std::filesystem::path video;                // Video: the file
  int camera_index = 0;                       // Camera: /dev/video<index>
  std::filesystem::path truth;                // synth truth.yaml (camera model, true poses); may be empty
  std::string factor;                         // dataset's suggested factor SPEC (meta "factor"); may be empty
  int mask_positive = 255;                    // mask value of the class (meta "positive": 255 or 0)
  size_t masks_found = 0;                     // how many frames have a ground-truth mask
};

// The masks folder of a dataset: meta "masks" (relative to the workspace) or a "masks" folder
// beside the images' folder (images/NNN.png <-> masks/NNN.png). Empty when there is none.
std::filesystem::path find_masks_dir(const io::Workspace& workspace, const io::Dataset& dataset);
// True for image sets and mask sets that come with masks, and for videos.
bool is_segmentation_dataset(const io::Workspace& workspace, const io::Dataset& dataset);
// Resolves the dataset's files, masks (matched by stem) and truth file.
SegSourceSpec make_source_spec(const io::Workspace& workspace, const io::Dataset& dataset);

class FrameReader {
 public:
  struct Frame {
    int index = 0;            // frame number (camera: counts up from 0)
    std::string name;         // file stem or "frame N"
    cv::Mat bgr;              // CV_8UC3; empty on error
    cv::Mat truth;            // class mask (255 = class) or empty when the frame has none
    std::string error;        // why the frame is missing, for the panel and the log
  };

  FrameReader();
  ~FrameReader();  // stops and joins the reader thread (closes the camera)
  FrameReader(const FrameReader&) = delete;
  FrameReader& operator=(const FrameReader&) = delete;

  // Replaces the source; the reader opens it on its thread (a video or camera open can take a while).
  void open(const SegSourceSpec& spec);
  void close();
  // Asks for frame `index` (ignored for a camera, which delivers its next grab).
  void request(int index);
  // The newest decoded frame, once.
  std::optional<Frame> poll();
  // Blocks up to timeout_ms for the pending request (headless rendering shows the first frame).
  std::optional<Frame> wait(int timeout_ms);
  bool busy() const;
  // Frames in the source: files, the video's frame count; -1 for a camera or while opening.
  int frame_count() const;
  double video_fps() const;     // the video's or camera's frame rate (0 = unknown)
  std::string status() const;   // e.g. "camera /dev/video0 not found"; empty when fine
  const SegSourceSpec& spec() const { return spec_; }

 private:
  void run();
  Frame read_frame(const SegSourceSpec& spec, int index);

  SegSourceSpec spec_;  // UI thread copy
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::thread thread_;
  bool stopping_ = false;
  bool reopen_ = false;
  SegSourceSpec pending_spec_;
  std::optional<int> pending_index_;
  bool working_ = false;
  std::optional<Frame> ready_;
  int frame_count_ = -1;
  double fps_ = 0;
  std::string status_;
  struct Capture;
  std::unique_ptr<Capture> capture_;  // reader thread only
};

}  // namespace furrow::app
