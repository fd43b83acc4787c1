// `furrow synth lidarscene` and `furrow refine lidar` run as a user runs them: a drifted extrinsic
// is found drifted and refined back to the simulator's truth, the truth is still right, flat
// ground is refused as not enough structure, and bad inputs give one clear error.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <regex>

#include "core/io/extrinsic_file.h"
#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;

namespace {

using furrow::test::CliRun;
CliRun run(const std::string& args) { return furrow::test::run_furrow(args); }

std::string last_line(const std::string& out) { return out.substr(out.find_last_of('\n', out.size() - 2) + 1); }

std::string pairs(const fs::path& dir, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    char b[64];
    std::snprintf(b, sizeof b, "image_%03d.png' --cloud '", i);
    s += " --image '" + (dir / b).string() + (dir / ("cloud_00" + std::to_string(i) + ".pcd")).string() + "'";
  }
  return s;
}

TEST(RefineLidarCli, DriftedExtrinsicIsRefinedAndTheTruthIsStillRight) {
  const fs::path dir = fs::path(FURROW_TEST_OUTPUT_DIR) / "refine_lidar";
  fs::remove_all(dir);
  const CliRun synth = run("synth lidarscene --out '" + dir.string() + "' --seed 4 --frames 2 --width 640");
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const std::string common = "refine lidar" + pairs(dir, 2) + " --intrinsics '" + (dir / "intrinsics.yaml").string() + "'";

  const CliRun r = run(common + " --extrinsic '" + (dir / "extrinsic_start.yaml").string() + "' --out '" + (dir / "refined.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::regex_search(last_line(r.output), std::regex(R"(^verdict=drifted rotation_change_deg=[12]\.[0-9]{3} translation_change_m=0\.0[3-6][0-9]{2}\n$)")))
      << r.output;
  EXPECT_NE(r.output.find("image_001.png + cloud_001.pcd"), std::string::npos) << r.output;
  const furrow::io::ExtrinsicRecord truth = furrow::io::read_extrinsic(dir / "extrinsic_truth.yaml");
  const furrow::io::ExtrinsicRecord refined = furrow::io::read_extrinsic(dir / "refined.json");
  // Measured for seed 4 with 2 frames at 640 x 360: 0.060 deg and 2.8 mm (the core test's
  // DISABLED_MeasureOverSeeds with FURROW_REFINE_FRAMES=2); the worst seeds are the core test's.
  EXPECT_LT(refined.camera_from_lidar.rotation_angle_deg_to(truth.camera_from_lidar), 0.2);
  EXPECT_LT((refined.camera_from_lidar.translation - truth.camera_from_lidar.translation).norm(), 0.01);

  const CliRun t = run(common + " --extrinsic '" + (dir / "extrinsic_truth.yaml").string() + "' --out '" + (dir / "same.tf").string() + "'");
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_TRUE(std::regex_search(last_line(t.output), std::regex(R"(^verdict=still_right rotation_change_deg=0\.[0-3][0-9]{2} translation_change_m=0\.0[0-2][0-9]{2}\n$)")))
      << t.output;
  EXPECT_TRUE(fs::exists(dir / "same.tf"));

  const CliRun bad = run(common + " --extrinsic '" + (dir / "extrinsic_truth.yaml").string() + "' --out '" + (dir / "x.bin").string() + "'");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("name it .yaml, .json, .urdf or .tf"), std::string::npos) << bad.output;
  const CliRun mis = run("refine lidar --image '" + (dir / "image_000.png").string() + "' --intrinsics '" + (dir / "intrinsics.yaml").string() +
                         "' --cloud '" + (dir / "cloud_000.pcd").string() + "' '" + (dir / "cloud_001.pcd").string() + "' --extrinsic '" +
                         (dir / "extrinsic_truth.yaml").string() + "' --out '" + (dir / "y.yaml").string() + "'");
  EXPECT_NE(mis.exit_code, 0);
  EXPECT_NE(mis.output.find("--image has 1 files but --cloud has 2"), std::string::npos) << mis.output;
  EXPECT_FALSE(fs::exists(dir / "y.yaml"));
}

TEST(RefineLidarCli, FlatGroundIsInsufficientAndKeepsTheGivenExtrinsic) {
  const fs::path dir = fs::path(FURROW_TEST_OUTPUT_DIR) / "refine_lidar_flat";
  fs::remove_all(dir);
  const CliRun synth = run("synth lidarscene --out '" + dir.string() + "' --frames 1 --width 640 --featureless");
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  const CliRun r = run("refine lidar" + pairs(dir, 1) + " --intrinsics '" + (dir / "intrinsics.yaml").string() + "' --extrinsic '" +
                       (dir / "extrinsic_start.yaml").string() + "' --out '" + (dir / "out.yaml").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(last_line(r.output), "verdict=insufficient rotation_change_deg=0.000 translation_change_m=0.0000\n") << r.output;
  EXPECT_NE(r.output.find("lacks structure"), std::string::npos) << r.output;
  const auto start = furrow::io::read_extrinsic(dir / "extrinsic_start.yaml"), out = furrow::io::read_extrinsic(dir / "out.yaml");
  EXPECT_LT(out.camera_from_lidar.rotation_angle_deg_to(start.camera_from_lidar), 1e-6);
}

}  // namespace
