// Aisle renderer: determinism, camera, true line, and the acceptance on small renders:
// triangle method within 2 cm and 1 degree at 10/15 cm offset and 5/10 degree heading.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/seg/navline.h"
#include "core/seg/segment.h"
#include "core/synth/farm_dataset.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"

namespace furrow::synth {
namespace {

AisleOptions small_aisle() {
  AisleOptions a;
  a.camera.width = 480;
  a.camera.height = 270;
  return a;
}

}  // namespace

TEST(FarmAisle, SameSeedSameBytesOtherSeedOtherFloor) {
  const AisleOptions a = small_aisle();
  const FarmImage x = render_aisle(a, {0.1, 2, 0.5}, 4), y = render_aisle(a, {0.1, 2, 0.5}, 4);
  EXPECT_EQ(cv::countNonZero(x.image_bgr.reshape(1) != y.image_bgr.reshape(1)), 0);
  EXPECT_EQ(cv::countNonZero(x.mask != y.mask), 0);
  const FarmImage z = render_aisle(a, {0.1, 2, 0.5}, 5);
  EXPECT_GT(cv::countNonZero(x.image_bgr.reshape(1) != z.image_bgr.reshape(1)), 1000);
  EXPECT_EQ(cv::countNonZero(x.mask != z.mask), 0);  // the geometry does not depend on the seed
}

TEST(FarmAisle, CameraMatrixFromDiagonalFov) {
  FarmCamera c;
  c.width = 1920;
  c.height = 1080;
  const cv::Matx33d K = c.camera_matrix();
  // Half diagonal 1101.4 px over tan(39 deg) = 0.8098.
  EXPECT_NEAR(K(0, 0), 0.5 * std::hypot(1920.0, 1080.0) / std::tan(39.0 * 3.14159265358979 / 180), 1e-9);
  EXPECT_NEAR(K(0, 0), 1360.1, 0.5);
  EXPECT_DOUBLE_EQ(K(0, 2), 959.5);
}

TEST(FarmAisle, MaskIsTheRoadBetweenItsTrueBoundaries) {
  // Straight ahead, centred: the road's edges on the floor are x = +-0.55 m, so on any row below
  // the horizon the mask spans the projections of those two floor points.
  const AisleOptions a = small_aisle();
  const FarmImage img = render_aisle(a, {0, 0, 0}, 1);
  const cv::Matx33d K = a.camera.camera_matrix();
  const double t = 8 * 3.14159265358979 / 180;
  const int v = 250;
  const double yn = (v - K(1, 2)) / K(1, 1);
  const double scale = 0.45 / (yn * std::cos(t) + std::sin(t));  // floor distance along the ray
  const double half_width_px = 0.55 / scale * K(0, 0);
  const int count = cv::countNonZero(img.mask.row(v));
  EXPECT_NEAR(count, 2 * half_width_px, 3.0);
  // The true line is vertical through the principal point when centred and straight.
  EXPECT_NEAR(img.nav_line_px[0], K(0, 2), 1e-6);
  EXPECT_NEAR(img.nav_line_px[2], K(0, 2), 1e-6);
}

TEST(FarmAisle, TriangleMethodRecoversPoseWithin2cmAnd1deg) {
  const AisleOptions a = small_aisle();
  seg::GroundCamera cam;
  cam.camera_matrix = a.camera.camera_matrix();
  const FarmPose poses[6] = {{0.10, 0, 0.3}, {0.15, 0, 1.1}, {0, 5, 1.7}, {0, 10, 2.1}, {-0.15, 0, 0.9}, {0, -10, 0.2}};
  for (const FarmPose& p : poses) {
    const FarmImage img = render_aisle(a, p, 8);
    const seg::SegmentResult s = seg::segment_fast(img.image_bgr, seg::SegmentOptions{});
    const seg::NavLineResult line = seg::fit_navigation_line(s.mask, seg::NavOptions{});
    ASSERT_TRUE(line.found) << line.reason;
    const seg::GroundLine g = seg::line_to_ground(line.line, cam, img.image_bgr.rows);
    ASSERT_TRUE(g.valid) << g.reason;
    EXPECT_NEAR(g.lateral_m, p.lateral_offset_m, 0.02) << "offset " << p.lateral_offset_m << " heading " << p.heading_deg;
    EXPECT_NEAR(g.heading_deg, p.heading_deg, 1.0) << "offset " << p.lateral_offset_m << " heading " << p.heading_deg;
  }
}

TEST(FarmDataset, WritesImagesMasksAndTruth) {
  const std::filesystem::path dir = std::filesystem::path(FURROW_TEST_OUTPUT_DIR) / "farm_aisle";
  std::filesystem::remove_all(dir);
  FarmDatasetOptions o;
  o.aisle = small_aisle();
  o.aisle.camera.width = 96;
  o.aisle.camera.height = 54;
  o.seed = 3;
  o.poses = pair_poses({0.1, 0.15}, {0, 5}, 0, 3, 2.5);
  const FarmDatasetReport r = write_farm_dataset(dir, o);
  EXPECT_EQ(r.images_written, 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "images" / "001.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "masks" / "001.png"));
  cv::FileStorage fs((dir / "truth.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K;
  fs["camera_matrix"] >> K;
  EXPECT_EQ(K.rows, 3);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["camera_height_m"]), 0.45);
  const cv::FileNode images = fs["images"];
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(static_cast<std::string>(images[1]["file"]), "images/001.png");
  EXPECT_EQ(static_cast<std::string>(images[1]["mask"]), "masks/001.png");
  EXPECT_DOUBLE_EQ(static_cast<double>(images[1]["lateral_offset_m"]), 0.15);
  EXPECT_DOUBLE_EQ(static_cast<double>(images[1]["heading_deg"]), 5.0);
  // navline --calib truth.yaml reads the intrinsics from it.
  const seg::GroundCamera cam = seg::read_ground_camera((dir / "truth.yaml").string(), 0.45, 8);
  EXPECT_NEAR(cam.camera_matrix(0, 0), o.aisle.camera.camera_matrix()(0, 0), 1e-9);
}

TEST(FarmDataset, PosesPairElementByElement) {
  const std::vector<FarmPose> p = pair_poses({0.10, 0.15, 0, 0}, {0, 0, 5, 10}, 0, 1, 2.5);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_DOUBLE_EQ(p[2].heading_deg, 5);
  EXPECT_DOUBLE_EQ(p[1].lateral_offset_m, 0.15);
  EXPECT_EQ(pair_poses({0.1}, {0, 5, 10}, 0, 1, 2.5).size(), 3u);  // one value repeats
  EXPECT_THROW(pair_poses({0.1, 0.2}, {0, 5, 10}, 0, 1, 2.5), Error);
  EXPECT_EQ(pair_poses({}, {}, 6, 1, 2.5).size(), 6u);
  EXPECT_THROW(render_aisle(small_aisle(), {0.7, 0, 0}, 1), Error);  // off the road
}

}  // namespace furrow::synth
