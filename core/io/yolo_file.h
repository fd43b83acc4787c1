// YOLO-format detection files (one per image, as YOLOv5's `detect.py --save-txt --save-conf`
// writes them): a line per box, `class cx cy w h [conf]`, coordinates normalised to 0..1 by the
// image size. The stem detector's output that the Camera–LiDAR view draws beside the obstacles.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace furrow::io {

struct Detection {
  int class_id = 0;
  double cx_px = 0, cy_px = 0, width_px = 0, height_px = 0;  // box centre and size, pixels
  double confidence = 1;                                     // 1 where the file has no column
  double left() const { return cx_px - 0.5 * width_px; }
  double top() const { return cy_px - 0.5 * height_px; }
  double right() const { return cx_px + 0.5 * width_px; }
  double bottom() const { return cy_px + 0.5 * height_px; }
};

// Parses the file's text for an image of width x height pixels; `name` starts every error.
// Refuses non-numbers, NaN, coordinates outside 0..1 (with a small tolerance for rounding),
// empty boxes, negative or fractional class ids, and more than 100000 lines.
std::vector<Detection> decode_yolo(std::string_view text, int image_width, int image_height,
                                   const std::string& name = "detections");
std::vector<Detection> read_yolo(const std::filesystem::path& path, int image_width, int image_height);

}  // namespace furrow::io
