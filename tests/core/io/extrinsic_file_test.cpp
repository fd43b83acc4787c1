// Extrinsic files: every format round-trips the transform, TF and URDF mean what ROS means by
// them (checked against the transform applied to a point), and broken files are refused.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/io/extrinsic_file.h"
#include "core/util/error.h"

namespace furrow::io {
namespace {

ExtrinsicRecord sample() {
  ExtrinsicRecord r;
  Eigen::Matrix3d base;
  base << 0, -1, 0, 0, 0, -1, 1, 0, 0;  // LiDAR x forward, z up -> camera z forward, y down
  const Eigen::Matrix3d tweak =
      (Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(-0.02, Eigen::Vector3d::UnitY())).toRotationMatrix();
  r.camera_from_lidar = camera::Pose(tweak * base, {0.05, -0.12, 0.08});
  r.sigma = std::array<double, 6>{0.001, 0.002, 0.0015, 0.004, 0.005, 0.006};
  return r;
}

std::string error_of(const std::string& text) {
  try {
    decode_extrinsic(text, "ext.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ExtrinsicFile, EveryFormatRoundTrips) {
  const ExtrinsicRecord r = sample();
  const Eigen::Vector3d p(4.0, 1.5, -0.3);  // a LiDAR point
  const Eigen::Vector3d want = r.camera_from_lidar * p;
  for (ExtrinsicFormat f : {ExtrinsicFormat::Yaml, ExtrinsicFormat::Json, ExtrinsicFormat::Tf, ExtrinsicFormat::Urdf}) {
    const std::string text = encode_extrinsic(r, f);
    EXPECT_TRUE(looks_like_extrinsic(text)) << text;
    const ExtrinsicRecord back = decode_extrinsic(text, "x");
    EXPECT_LT((back.camera_from_lidar * p - want).norm(), 1e-9) << text;
    EXPECT_EQ(back.parent_frame, "camera");
    EXPECT_EQ(back.child_frame, "lidar");
    if (f == ExtrinsicFormat::Yaml || f == ExtrinsicFormat::Json) {
      ASSERT_TRUE(back.sigma.has_value());
      EXPECT_DOUBLE_EQ((*back.sigma)[4], 0.005);
    }
  }
}

TEST(ExtrinsicFile, TfAndUrdfFollowRosConventions) {
  // static_transform_publisher 1 2 3 0 0 0.7071068 0.7071068 camera lidar: the lidar frame is the
  // camera frame turned 90° about z and moved by (1,2,3); a point on the lidar's x axis lands at (1,3,3).
  const ExtrinsicRecord tf = decode_extrinsic("1 2 3 0 0 0.7071068 0.7071068 camera lidar\n", "t.tf");
  EXPECT_LT((tf.camera_from_lidar * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 3, 3)).norm(), 1e-6);
  // URDF rpy = roll about x, then pitch about y, then yaw about z (fixed axes): yaw 90° as above.
  const ExtrinsicRecord u = decode_extrinsic(
      "<robot name=\"r\"><joint name=\"j\" type=\"fixed\"><parent link=\"cam\"/><child link=\"velo\"/>"
      "<origin xyz=\"1 2 3\" rpy=\"0 0 1.5707963267948966\"/></joint></robot>",
      "r.urdf");
  EXPECT_LT((u.camera_from_lidar * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 3, 3)).norm(), 1e-9);
  EXPECT_EQ(u.parent_frame, "cam");
  EXPECT_EQ(u.child_frame, "velo");
}

TEST(ExtrinsicFile, BrokenFilesAreRefusedWithTheReason) {
  const std::string head = "camera_from_lidar: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n   data: [ ";
  EXPECT_NE(error_of(head + "1,0,0,0, 0,1,0,0, 0,0,-1,0, 0,0,0,1 ]\n").find("reflection"), std::string::npos);
  EXPECT_NE(error_of(head + "2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1 ]\n").find("not a rotation"), std::string::npos);
  EXPECT_NE(error_of(head + "1,0,0,0, 0,1,0,0, 0,0,1,0, 1,0,0,1 ]\n").find("last row"), std::string::npos);
  EXPECT_NE(error_of(head + "1,0,0,.nan, 0,1,0,0, 0,0,1,0, 0,0,0,1 ]\n").find("ext.yaml"), std::string::npos);
  EXPECT_NE(error_of(head + "1,0,0,0, 0,1,0,0, 0,0,1,0 ]\n").find("16 numbers"), std::string::npos);
  EXPECT_NE(error_of("1 2 3 0 0 0 2 camera lidar\n").find("norm"), std::string::npos);
  EXPECT_NE(error_of("1 2 3 0 0 0 1 camera lidar;rm\n").find("frame name"), std::string::npos);
  EXPECT_NE(error_of("1 2 3 0 0 nan 1\n").find("finite"), std::string::npos);
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of("{\"camera_from_lidar\": [[1,0,0,0],[0,1,0,0],[0,0,1,0]]}").find("16"), std::string::npos);
  ExtrinsicRecord bad = sample();
  bad.parent_frame = "cam\"/><evil";
  EXPECT_THROW(encode_extrinsic(bad, ExtrinsicFormat::Urdf), Error);
}

}  // namespace
}  // namespace furrow::io
