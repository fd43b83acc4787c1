// Loads an image file off the UI thread: request() starts the read, poll() hands the decoded
// image over once it is there. Panels use it so that decoding a 1080p PNG never stalls a frame.
#pragma once
#include <filesystem>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace furrow::app {

class AsyncImage {
 public:
  struct Loaded {
    std::string path;
    cv::Mat image;      // empty when it could not be read
    std::string error;  // why, for the log and the panel
  };

  // Starts reading `path` (colour as BGR, or unchanged depth when `unchanged`). A request for
  // the path already loaded or loading is ignored.
  void request(const std::filesystem::path& path, bool unchanged = false);
  // The finished load, once; std::nullopt while reading or when nothing was requested.
  std::optional<Loaded> poll();
  bool loading() const { return pending_.valid(); }
  ~AsyncImage();
  const std::string& current_path() const { return requested_; }

 private:
  void reap();
  std::future<Loaded> pending_;
  // Superseded reads: a std::async future blocks in its destructor, so they are kept here
  // until they finish rather than stalling the UI thread.
  std::vector<std::future<Loaded>> abandoned_;
  std::string requested_;
};

}  // namespace furrow::app
