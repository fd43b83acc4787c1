// YOLO txt parsing; see yolo_file.h.
#include "core/io/yolo_file.h"

#include <charconv>
#include <cmath>

#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace furrow::io {
namespace {

constexpr size_t kMaxLines = 100000;
constexpr double kSlack = 1e-3;  // writers round to 6 digits; a box may touch the edge

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

}  // namespace

std::vector<Detection> decode_yolo(std::string_view text, int image_width, int image_height, const std::string& name) {
  require(image_width > 0 && image_height > 0, name + ": the image size must be known to read YOLO boxes");
  std::vector<Detection> out;
  size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    require(line_no <= kMaxLines, name + ": more than " + std::to_string(kMaxLines) + " lines: not a detection file?");
    double v[6];
    int count = 0;
    size_t i = 0;
    bool junk = false;
    while (i < line.size()) {
      while (i < line.size() && is_space(line[i])) ++i;
      if (i == line.size()) break;
      const size_t s = i;
      while (i < line.size() && !is_space(line[i])) ++i;
      if (count == 6) {
        junk = true;
        break;
      }
      const auto r = std::from_chars(line.data() + s, line.data() + i, v[count]);
      if (r.ec != std::errc() || r.ptr != line.data() + i || !std::isfinite(v[count])) {
        junk = true;
        break;
      }
      ++count;
    }
    if (count == 0 && !junk) continue;  // blank line
    const std::string where = name + " line " + std::to_string(line_no) + ": ";
    require(!junk && (count == 5 || count == 6),
            where + "expected 'class cx cy w h [conf]' (5 or 6 numbers), got '" + std::string(line.substr(0, 80)) + "'");
    require(v[0] >= 0 && v[0] <= 1e6 && v[0] == std::floor(v[0]), where + "the class must be a whole number >= 0");
    for (int k = 1; k <= 4; ++k)
      require(v[k] >= -kSlack && v[k] <= 1 + kSlack,
              where + "coordinates are normalised to 0..1 by the image size; got " + std::to_string(v[k]) +
                  " (pixel coordinates? divide by the image width and height)");
    require(v[3] > 0 && v[4] > 0, where + "the box has no area");
    require(count == 5 || (v[5] >= 0 && v[5] <= 1), where + "the confidence must be within 0..1");
    Detection d;
    d.class_id = static_cast<int>(v[0]);
    d.cx_px = v[1] * image_width;
    d.cy_px = v[2] * image_height;
    d.width_px = v[3] * image_width;
    d.height_px = v[4] * image_height;
    d.confidence = count == 6 ? v[5] : 1.0;
    out.push_back(d);
  }
  return out;
}

std::vector<Detection> read_yolo(const std::filesystem::path& path, int image_width, int image_height) {
  return decode_yolo(read_file(path), image_width, image_height, path.string());
}

}  // namespace furrow::io
