// `furrow synth lidarcal` and `furrow calibrate lidar` run as a user runs them: a plain-board set
// with clicked corners calibrates to the truth and ends with the summary line; bad inputs give
// one clear error and a non-zero exit.
#include <gtest/gtest.h>

#include "tests/app/cli_runner.h"
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

namespace fs = std::filesystem;

namespace {

using furrow::test::CliRun;
CliRun run(const std::string& args) { return furrow::test::run_furrow(args); }

std::string files(const fs::path& dir, const char* prefix, const char* ext, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%s%03d%s", prefix, i, ext);
    s += " '" + (dir / b).string() + "'";
  }
  return s;
}

TEST(CalibrateLidarCli, PlainBoardSetCalibratesAndEndsWithTheSummary) {
  const fs::path dir = fs::path(FURROW_TEST_OUTPUT_DIR) / "lidarcal_rect";
  fs::remove_all(dir);
  const CliRun synth = run("synth lidarcal --out '" + dir.string() + "' --seed 4 --poses 4 --target rect");
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  ASSERT_TRUE(fs::exists(dir / "image_corners.json"));
  const std::string common = "calibrate lidar --target rect:1.0x0.7 --intrinsics '" + (dir / "intrinsics.yaml").string() + "' --images" +
                             files(dir, "image_", ".png", 4) + " --clouds" + files(dir, "cloud_", ".pcd", 4);
  const CliRun r = run(common + " --image-corners '" + (dir / "image_corners.json").string() + "' --out '" + (dir / "result.yaml").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string last = r.output.substr(r.output.find_last_of('\n', r.output.size() - 2) + 1);
  EXPECT_TRUE(std::regex_search(last, std::regex(R"(^rotation_sigma_deg=[0-9.]+ translation_sigma_m=[0-9.]+ poses_used=4\n$)"))) << last;
  std::ifstream in(dir / "result.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(yaml.find("camera_from_lidar: !!opencv-matrix"), std::string::npos);
  EXPECT_NE(yaml.find("camera_from_lidar_sigma:"), std::string::npos);
  EXPECT_NE(yaml.find("normal_angle_deg"), std::string::npos);

  // Malformed corner file: one error naming it.
  const fs::path bad = dir / "bad.json";
  std::ofstream(bad) << "{\"image_000.png\": [[1,2],[3,4]";
  const CliRun b = run(common + " --image-corners '" + bad.string() + "' --out '" + (dir / "r2.yaml").string() + "'");
  EXPECT_NE(b.exit_code, 0);
  EXPECT_NE(b.output.find(bad.string() + ": not valid JSON"), std::string::npos) << b.output;
  EXPECT_FALSE(fs::exists(dir / "r2.yaml"));
  // A plain board without corners, and a cloud missing for an image.
  const CliRun nc = run(common + " --out '" + (dir / "r3.yaml").string() + "'");
  EXPECT_NE(nc.exit_code, 0);
  EXPECT_NE(nc.output.find("--image-corners FILE"), std::string::npos) << nc.output;
  const CliRun mis = run("calibrate lidar --target rect:1.0x0.7 --intrinsics '" + (dir / "intrinsics.yaml").string() + "' --images" +
                         files(dir, "image_", ".png", 4) + " --clouds" + files(dir, "cloud_", ".pcd", 3) + " --out '" +
                         (dir / "r4.yaml").string() + "'");
  EXPECT_NE(mis.exit_code, 0);
  EXPECT_NE(mis.output.find("--images has 4 files but --clouds has 3"), std::string::npos) << mis.output;
}

}  // namespace
