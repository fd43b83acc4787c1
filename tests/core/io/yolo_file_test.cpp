// YOLO detection files: the columns YOLOv5 writes, and one clear error for each kind of junk.
#include <gtest/gtest.h>

#include "core/io/yolo_file.h"
#include "core/util/error.h"

namespace furrow::io {
namespace {

std::string error_of(const std::string& text) {
  try {
    decode_yolo(text, 640, 480, "dets.txt");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(YoloFile, ReadsBoxesInPixelsWithAndWithoutConfidence) {
  const auto d = decode_yolo("0 0.5 0.5 0.25 0.5\n\n3 0.1 0.2 0.05 0.1 0.87\r\n", 640, 480, "dets.txt");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].class_id, 0);
  EXPECT_DOUBLE_EQ(d[0].cx_px, 320);
  EXPECT_DOUBLE_EQ(d[0].height_px, 240);
  EXPECT_DOUBLE_EQ(d[0].left(), 240);
  EXPECT_DOUBLE_EQ(d[0].confidence, 1.0);
  EXPECT_EQ(d[1].class_id, 3);
  EXPECT_DOUBLE_EQ(d[1].cy_px, 96);
  EXPECT_DOUBLE_EQ(d[1].confidence, 0.87);
  EXPECT_TRUE(decode_yolo("", 640, 480).empty());
}

TEST(YoloFile, RefusesJunkWithTheLineNumber) {
  EXPECT_NE(error_of("0 320 240 50 60\n").find("pixel coordinates?"), std::string::npos);
  EXPECT_NE(error_of("0 0.5 0.5 0.1\n").find("5 or 6 numbers"), std::string::npos);
  EXPECT_NE(error_of("0 0.5 0.5 0.1 0.1 0.9 7\n").find("5 or 6 numbers"), std::string::npos);
  EXPECT_NE(error_of("0 0.5 nan 0.1 0.1\n").find("5 or 6 numbers"), std::string::npos);
  EXPECT_NE(error_of("-1 0.5 0.5 0.1 0.1\n").find("whole number"), std::string::npos);
  EXPECT_NE(error_of("1.5 0.5 0.5 0.1 0.1\n").find("whole number"), std::string::npos);
  EXPECT_NE(error_of("0 0.5 0.5 0 0.1\n").find("no area"), std::string::npos);
  EXPECT_NE(error_of("0 0.5 0.5 0.1 0.1 1.5\n").find("confidence"), std::string::npos);
  EXPECT_NE(error_of("0 0.5 0.5 0.1 0.1\n0 a b c d\n").find("dets.txt line 2"), std::string::npos);
  EXPECT_THROW(decode_yolo("0 0.5 0.5 0.1 0.1\n", 0, 480), Error);
}

}  // namespace
}  // namespace furrow::io
