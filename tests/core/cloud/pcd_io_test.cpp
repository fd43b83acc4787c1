// PCD reader and writer: binary round trip, ASCII files as PCL writes them, and clear
// rejections of NaNs, truncated data and inconsistent headers.
#include <gtest/gtest.h>

#include <cstring>

#include "core/cloud/pcd_io.h"
#include "core/util/error.h"

namespace furrow::cloud {
namespace {

PointCloud sample_cloud() {
  PointCloud c;
  for (int i = 0; i < 50; ++i) {
    LidarPoint p;
    p.x = 0.5f * i;
    p.y = -0.25f * i;
    p.z = 0.01f * i - 0.3f;
    p.intensity = static_cast<float>(i % 101);
    p.ring = static_cast<std::uint16_t>(i % 16);
    p.azimuth_deg = 0.2f * i;
    c.points.push_back(p);
  }
  return c;
}

std::string error_of(const std::string& bytes) {
  try {
    decode_pcd(bytes, "test.pcd");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PcdIo, BinaryRoundTrip) {
  const PointCloud c = sample_cloud();
  const std::string bytes = encode_pcd(c);
  // Header fields exactly as the issue asks.
  EXPECT_NE(bytes.find("FIELDS x y z intensity ring azimuth\n"), std::string::npos);
  EXPECT_NE(bytes.find("DATA binary\n"), std::string::npos);
  const PointCloud back = decode_pcd(bytes);
  ASSERT_EQ(back.size(), c.size());
  EXPECT_TRUE(back.has_ring && back.has_intensity && back.has_azimuth);
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(back.points[i].x, c.points[i].x);
    EXPECT_EQ(back.points[i].z, c.points[i].z);
    EXPECT_EQ(back.points[i].ring, c.points[i].ring);
    EXPECT_EQ(back.points[i].azimuth_deg, c.points[i].azimuth_deg);
  }
  // Record size: 4 * 5 floats + 2 for the ring = 22 bytes a point after the header.
  const size_t header = bytes.find("DATA binary\n") + std::strlen("DATA binary\n");
  EXPECT_EQ(bytes.size() - header, 22u * c.size());
}

TEST(PcdIo, ReadsAsciiWithOtherFieldLayouts) {
  // A PCL-style ASCII file: x y z rgb (rgb skipped), no ring or azimuth.
  const std::string ascii =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\n"
      "COUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
      "1.5 2 3 4.2108e+06\n-1 0.25 7 0\n0 0 0 1\n";
  const PointCloud c = decode_pcd(ascii);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_FALSE(c.has_ring);
  EXPECT_FLOAT_EQ(c.points[0].x, 1.5f);
  EXPECT_FLOAT_EQ(c.points[1].y, 0.25f);
  EXPECT_FLOAT_EQ(c.points[1].z, 7.0f);
}

TEST(PcdIo, ReadsBinaryWithDoublesAndIntegerRing) {
  // x y z as F8 and ring as U1: a layout the writer does not produce.
  std::string b = "VERSION 0.7\nFIELDS x y z ring\nSIZE 8 8 8 1\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  for (int i = 0; i < 2; ++i) {
    const double xyz[3] = {1.0 + i, -2.0, 0.5 * i};
    b.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    b.push_back(static_cast<char>(7 + i));
  }
  const PointCloud c = decode_pcd(b);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FLOAT_EQ(c.points[1].x, 2.0f);
  EXPECT_EQ(c.points[1].ring, 8);
  EXPECT_FALSE(c.has_intensity);
}

TEST(PcdIo, RejectsNaNAndBadHeadersWithReasons) {
  const std::string head = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  EXPECT_NE(error_of(head + "DATA ascii\n1 2 3\nnan 0 0\n").find("NaN"), std::string::npos);
  EXPECT_NE(error_of(head + "DATA ascii\n1 2 3\n").find("truncated"), std::string::npos);
  EXPECT_NE(error_of(head + "DATA ascii\n1 2 3\n4              \n").find("ends after 1 of 2"), std::string::npos);
  EXPECT_NE(error_of(head + "DATA binary\nabc").find("truncated"), std::string::npos);
  EXPECT_NE(error_of(head + "DATA binary_compressed\n").find("8-byte size header"), std::string::npos);
  EXPECT_NE(error_of("VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n")
                .find("inconsistent"),
            std::string::npos);
  EXPECT_NE(error_of("VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2\n").find("x, y and z"),
            std::string::npos);
  EXPECT_NE(error_of(head.substr(0, head.find("POINTS")) + "POINTS 5\nDATA ascii\n").find("WIDTH x HEIGHT"),
            std::string::npos);
  EXPECT_NE(error_of("hello world\n").find("test.pcd"), std::string::npos);
  // Binary NaN too.
  std::string b = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n";
  const float xyz[3] = {1.0f, std::numeric_limits<float>::quiet_NaN(), 0.f};
  b.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  EXPECT_NE(error_of(b).find("NaN"), std::string::npos);
}

TEST(PcdIo, FileRoundTripAndMissingFile) {
  const std::filesystem::path dir = std::filesystem::path(FURROW_TEST_OUTPUT_DIR) / "pcd_io";
  std::filesystem::create_directories(dir);
  write_pcd(dir / "a.pcd", sample_cloud());
  EXPECT_EQ(read_pcd(dir / "a.pcd").size(), 50u);
  EXPECT_THROW(read_pcd(dir / "missing.pcd"), Error);
}

}  // namespace
}  // namespace furrow::cloud
