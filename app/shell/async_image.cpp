#include "app/shell/async_image.h"

#include <opencv2/imgcodecs.hpp>

namespace furrow::app {

void AsyncImage::request(const std::filesystem::path& path, bool unchanged) {
  if (path.string() == requested_) return;
  requested_ = path.string();
  reap();
  if (pending_.valid()) abandoned_.push_back(std::move(pending_));
  pending_ = std::async(std::launch::async, [p = requested_, unchanged] {
    Loaded l{p, cv::imread(p, unchanged ? cv::IMREAD_UNCHANGED : cv::IMREAD_COLOR), {}};
    if (l.image.empty()) l.error = std::filesystem::exists(p) ? "cannot decode " + p : "no such file " + p;
    return l;
  });
}

AsyncImage::~AsyncImage() = default;  // waits for reads still running: they hold no UI state

void AsyncImage::reap() {
  std::erase_if(abandoned_, [](std::future<Loaded>& f) { return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready; });
}

std::optional<AsyncImage::Loaded> AsyncImage::poll() {
  reap();
  if (!pending_.valid() || pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return std::nullopt;
  Loaded l = pending_.get();
  if (l.path != requested_) return std::nullopt;
  return l;
}

}  // namespace furrow::app
