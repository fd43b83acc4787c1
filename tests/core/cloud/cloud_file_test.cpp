// Point-cloud files: every writer round-trips through its reader (PCD ascii/binary/compressed,
// PLY ascii/binary, KITTI .bin), layouts other tools write are read (a hand-built LZF block,
// big-endian PLY, VERSION .7, mixed types), and lying or truncated files give one error naming
// the file without a large allocation.
#include <gtest/gtest.h>
#include <lzf.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "core/cloud/cloud_file.h"
#include "core/cloud/pcd_io.h"
#include "core/cloud/ply_io.h"
#include "core/util/error.h"
#include "tests/core/cloud/allocation_probe.h"

namespace furrow::cloud {
namespace {

PointCloud sample(bool attributes = true, int n = 40) {
  PointCloud c;
  c.has_intensity = c.has_ring = c.has_azimuth = attributes;
  for (int i = 0; i < n; ++i) {
    LidarPoint p;
    p.x = 0.1f * static_cast<float>(i) + 1.0f / 3.0f;  // not exactly representable in few digits
    p.y = -2.5f + 0.0371f * static_cast<float>(i);
    p.z = std::nextafter(0.25f, 1.0f) * static_cast<float>(i % 7);
    if (attributes) {
      p.intensity = static_cast<float>((i * 37) % 256);
      p.ring = static_cast<std::uint16_t>(i % 16);
      p.azimuth_deg = 359.8f - 0.2f * static_cast<float>(i);
    }
    c.points.push_back(p);
  }
  return c;
}

void expect_same(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.has_ring, b.has_ring);
  EXPECT_EQ(a.has_intensity, b.has_intensity);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.points[i].x, b.points[i].x) << i;
    EXPECT_EQ(a.points[i].y, b.points[i].y) << i;
    EXPECT_EQ(a.points[i].z, b.points[i].z) << i;
    EXPECT_EQ(a.points[i].intensity, b.points[i].intensity) << i;
    EXPECT_EQ(a.points[i].ring, b.points[i].ring) << i;
    EXPECT_EQ(a.points[i].azimuth_deg, b.points[i].azimuth_deg) << i;
  }
}

std::string error_of(const std::string& bytes, const std::string& name) {
  try {
    decode_cloud(bytes, name);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CloudFile, PcdRoundTripsInAllThreeEncodings) {
  for (bool attrs : {true, false}) {
    for (PcdData d : {PcdData::Ascii, PcdData::Binary, PcdData::BinaryCompressed}) {
      const PointCloud c = sample(attrs);
      const CloudReadResult r = decode_pcd_file(encode_pcd(c, d), "t.pcd");
      expect_same(c, r.cloud);
      EXPECT_EQ(r.info.fields.size(), attrs ? 6u : 3u);
    }
  }
  // An empty cloud is a valid file in each encoding.
  for (PcdData d : {PcdData::Ascii, PcdData::Binary, PcdData::BinaryCompressed})
    EXPECT_EQ(decode_pcd(encode_pcd(PointCloud{}, d), "e.pcd").size(), 0u);
}

TEST(CloudFile, ReadsAHandBuiltCompressedBlockFieldMajor) {
  // Built with liblzf directly, not with Furrow's writer: x y z as F4, then a U2 ring, field-major.
  const float xs[3] = {1, 2, 3}, ys[3] = {-1, -2, -3}, zs[3] = {0.5f, 0.25f, 0.125f};
  const std::uint16_t rings[3] = {4, 9, 15};
  std::string plain;
  plain.append(reinterpret_cast<const char*>(xs), 12).append(reinterpret_cast<const char*>(ys), 12);
  plain.append(reinterpret_cast<const char*>(zs), 12).append(reinterpret_cast<const char*>(rings), 6);
  std::string packed(plain.size() * 2 + 16, '\0');
  const unsigned n = lzf_compress(plain.data(), static_cast<unsigned>(plain.size()), packed.data(),
                                  static_cast<unsigned>(packed.size()));
  ASSERT_GT(n, 0u);
  std::string file =
      "# .PCD v.7 - Point Cloud Data file format\nVERSION .7\nFIELDS x y z ring\nSIZE 4 4 4 2\nTYPE F F F U\n"
      "COUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {n, static_cast<std::uint32_t>(plain.size())};
  file.append(reinterpret_cast<const char*>(sizes), 8).append(packed.data(), n);
  const PointCloud c = decode_pcd(file, "hand.pcd");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.points[1].x, 2.0f);
  EXPECT_EQ(c.points[2].y, -3.0f);
  EXPECT_EQ(c.points[2].z, 0.125f);
  EXPECT_EQ(c.points[1].ring, 9);
  EXPECT_FALSE(c.has_intensity);
}

TEST(CloudFile, ReadsMixedTypesAnyOrderAndMultiCountFields) {
  // time as F8 first, a 3-count normal, ring U2, intensity U1, then x y z: a layout no writer here makes.
  std::string b =
      "VERSION 0.7\nFIELDS time normal ring intensity z y x\nSIZE 8 4 2 1 4 4 4\nTYPE F F U U F F F\n"
      "COUNT 1 3 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  for (int i = 0; i < 2; ++i) {
    const double t = 1e9 + i;
    const float normal[3] = {0, 0, 1};
    const std::uint16_t ring = static_cast<std::uint16_t>(3 + i);
    const unsigned char intensity = static_cast<unsigned char>(200 + i);
    const float z = 0.5f * static_cast<float>(i), y = -1.0f, x = 10.0f + static_cast<float>(i);
    b.append(reinterpret_cast<const char*>(&t), 8).append(reinterpret_cast<const char*>(normal), 12);
    b.append(reinterpret_cast<const char*>(&ring), 2).append(reinterpret_cast<const char*>(&intensity), 1);
    b.append(reinterpret_cast<const char*>(&z), 4).append(reinterpret_cast<const char*>(&y), 4);
    b.append(reinterpret_cast<const char*>(&x), 4);
  }
  const CloudReadResult r = decode_pcd_file(b, "mixed.pcd");
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.cloud.points[1].x, 11.0f);
  EXPECT_EQ(r.cloud.points[1].z, 0.5f);
  EXPECT_EQ(r.cloud.points[1].ring, 4);
  EXPECT_EQ(r.cloud.points[1].intensity, 201.0f);
  EXPECT_EQ(r.info.fields.front(), "time");
}

TEST(CloudFile, OrganisedCloudsWithNaNCanBeSkipped) {
  const std::string f =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA ascii\n"
      "1 2 3\nnan nan nan\n4 5 6\n7 8 inf\n";
  EXPECT_NE(error_of(f, "org.pcd").find("NaN"), std::string::npos);
  CloudReadOptions o;
  o.skip_non_finite = true;
  const CloudReadResult r = decode_pcd_file(f, "org.pcd", o);
  EXPECT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.info.skipped_non_finite, 2u);
  EXPECT_EQ(r.info.height, 2u);
  EXPECT_EQ(r.cloud.points[1].x, 4.0f);
}

TEST(CloudFile, RingValuesThatDoNotFitAreRefused) {
  for (const char* ring : {"70000", "-1", "2.5"}) {
    const std::string f = std::string("VERSION 0.7\nFIELDS x y z ring\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nHEIGHT 1\n"
                                      "POINTS 1\nDATA ascii\n1 2 3 ") + ring + "\n";
    EXPECT_NE(error_of(f, "ring.pcd").find("ring"), std::string::npos) << ring;
  }
  EXPECT_EQ(decode_pcd("VERSION 0.7\nFIELDS x y z ring\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n"
                       "DATA ascii\n1 2 3 15\n").points[0].ring, 15);
}

TEST(CloudFile, LyingHeadersFailFastWithoutLargeAllocations) {
  const std::string head = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const std::string one_point("\x00\x00\x80\x3f\x00\x00\x00\x40\x00\x00\x40\x40", 12);
  std::string huge_compressed = head + "WIDTH 1000000000\nHEIGHT 1\nPOINTS 1000000000\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {4, 4000000000u};
  huge_compressed.append(reinterpret_cast<const char*>(sizes), 8).append("abcd");
  std::string claims_more = head + "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA binary_compressed\n";
  const std::uint32_t sizes2[2] = {1000, 36};
  claims_more.append(reinterpret_cast<const char*>(sizes2), 8).append("abcd");
  const struct {
    std::string bytes, name, expect;
  } cases[] = {
      {head + "WIDTH 1000000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1000000000\nDATA binary\n" + one_point,
       "huge.pcd", "truncated"},
      {head + "WIDTH 1000000000\nHEIGHT 1\nPOINTS 1000000000\nDATA ascii\n1 2 3\n", "huge_ascii.pcd", "truncated"},
      {huge_compressed, "huge_lzf.pcd", "header"},
      {claims_more, "short_lzf.pcd", "truncated"},
      {head + "WIDTH 2147483648\nHEIGHT 2147483648\nDATA binary\n", "wh.pcd", "truncated"},
      {head + "WIDTH 99999999999999999999\nHEIGHT 1\nDATA binary\n", "digits.pcd", "whole number"},
      {head + "WIDTH 4\nHEIGHT 1\nPOINTS 5\nDATA binary\n", "points.pcd", "WIDTH x HEIGHT"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1048577\nWIDTH 1\nHEIGHT 1\nDATA binary\n",
       "count.pcd", "COUNT"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 16\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA binary\n", "size.pcd", "SIZE"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n" + one_point,
       "huge.ply", "truncated"},
      {"ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\n"
       "end_header\n1 2 3\n",
       "huge_ascii.ply", "truncated"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n",
       "noend.ply", "end_header"},
      {one_point + "x", "odd.bin", "16-byte"},
      {"hello world\n", "what.txt", "not a point cloud"},
  };
  {
    test::AllocationProbe instrument_check;  // the probe itself must see a large allocation
    std::vector<char> big(5u << 20);
    EXPECT_GE(instrument_check.largest_bytes(), big.size());
  }
  for (const auto& c : cases) {
    test::AllocationProbe probe;
    const std::string e = error_of(c.bytes, c.name);
    EXPECT_NE(e.find(c.name), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.name << ": " << e;
    EXPECT_LT(probe.largest_bytes(), 1u << 20) << c.name;
  }
}

TEST(CloudFile, PlyRoundTripsAndReadsOtherToolsLayouts) {
  for (bool attrs : {true, false})
    for (PlyFormat f : {PlyFormat::Ascii, PlyFormat::BinaryLittleEndian}) {
      const PointCloud c = sample(attrs);
      expect_same(c, decode_ply(encode_ply(c, f), "t.ply").cloud);
    }
  // Big-endian doubles, a fixed-size element before the vertices and faces after them.
  std::string b =
      "ply\r\nformat binary_big_endian 1.0\r\ncomment from elsewhere\r\nelement camera 1\r\nproperty uchar id\r\n"
      "element vertex 2\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\nproperty uint8 laser_id\r\n"
      "element face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n";
  b.push_back('\x07');  // the camera element
  auto put_be = [&](double v) {
    unsigned char raw[8];
    std::memcpy(raw, &v, 8);
    for (int i = 7; i >= 0; --i) b.push_back(static_cast<char>(raw[i]));
  };
  put_be(1.5), put_be(-2), put_be(3), b.push_back('\x05');
  put_be(4), put_be(5.25), put_be(-6), b.push_back('\x0b');
  b.append("\x03\x00\x00\x00\x00", 5);
  const CloudReadResult r = decode_ply(b, "be.ply");
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.cloud.points[0].x, 1.5f);
  EXPECT_EQ(r.cloud.points[1].y, 5.25f);
  EXPECT_EQ(r.cloud.points[1].ring, 11);
  EXPECT_TRUE(r.cloud.has_ring);
}

TEST(CloudFile, KittiBinRoundTripsAndFilesDispatchByExtension) {
  PointCloud c = sample(false);
  c.has_intensity = true;
  for (size_t i = 0; i < c.size(); ++i) c.points[i].intensity = 0.01f * static_cast<float>(i);
  expect_same(c, decode_kitti_bin(encode_kitti_bin(c), "k.bin").cloud);

  const std::filesystem::path dir = std::filesystem::path(FURROW_TEST_OUTPUT_DIR) / "cloud_file";
  std::filesystem::create_directories(dir);
  const PointCloud full = sample(true);
  for (const char* name : {"a.pcd", "b.PLY", "c.bin"}) {
    write_cloud(dir / name, full, "binary");
    const CloudReadResult r = read_cloud(dir / name);
    EXPECT_EQ(r.cloud.size(), full.size()) << name;
    EXPECT_EQ(r.cloud.points[5].x, full.points[5].x) << name;
    EXPECT_TRUE(is_cloud_file(dir / name));
  }
  write_cloud(dir / "d.pcd", full, "binary_compressed");
  EXPECT_EQ(read_cloud(dir / "d.pcd").info.encoding, "binary_compressed");
  EXPECT_THROW(write_cloud(dir / "e.xyz", full), Error);
  EXPECT_THROW(read_cloud(dir / "missing.pcd"), Error);
  EXPECT_FALSE(is_cloud_file(dir / "x.png"));
}

// PCL's own converter reads what Furrow writes, and Furrow reads what PCL writes, in every encoding.
TEST(CloudFile, RoundTripsThroughPclsConverter) {
  const std::filesystem::path tool = "/usr/bin/pcl_convert_pcd_ascii_binary";
  ASSERT_TRUE(std::filesystem::exists(tool)) << "pcl-tools is not installed (packaging/install-deps.sh installs it)";
  const std::filesystem::path dir = std::filesystem::path(FURROW_TEST_OUTPUT_DIR) / "pcl_roundtrip";
  std::filesystem::create_directories(dir);
  const PointCloud c = sample(true, 500);
  for (PcdData ours : {PcdData::Ascii, PcdData::Binary, PcdData::BinaryCompressed}) {
    const std::filesystem::path in = dir / ("ours_" + std::to_string(static_cast<int>(ours)) + ".pcd");
    write_pcd(in, c, ours);
    for (int theirs = 0; theirs < 3; ++theirs) {
      const std::filesystem::path out = dir / ("pcl_" + std::to_string(static_cast<int>(ours)) + std::to_string(theirs) + ".pcd");
      std::filesystem::remove(out);
      const std::string cmd = tool.string() + " " + in.string() + " " + out.string() + " " + std::to_string(theirs) +
                              " 9 > " + (dir / "log.txt").string() + " 2>&1";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
      const CloudReadResult r = read_cloud(out);
      EXPECT_EQ(r.info.encoding, theirs == 0 ? "ascii" : theirs == 1 ? "binary" : "binary_compressed");
      expect_same(c, r.cloud);
    }
  }
}

}  // namespace
}  // namespace furrow::cloud
