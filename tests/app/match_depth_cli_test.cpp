// `furrow match` depth outputs: --truth-disparity on the Middlebury Aloe pair (its disparity
// error against aloeGT.png), and --depth-csv with --calib on the exact-disparity synthetic field,
// whose per-match depths are checked against the scene's known depth.
#include <gtest/gtest.h>

#include "tests/app/cli_runner.h"
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "core/io/calibration_file.h"
#include "core/synth/stereo_field.h"

namespace fs = std::filesystem;

namespace {

using furrow::test::CliRun;
CliRun furrow(const std::string& args) { return furrow::test::run_furrow(args); }

double value_after(const std::string& text, const std::string& key) {
  const size_t at = text.find(key + "=");
  if (at == std::string::npos) return NAN;
  return std::stod(text.substr(at + key.size() + 1));
}

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("furrow-matchdepth-" + std::to_string(::getpid()) + "-" +
                                                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(MatchDepthCli, AloeDisparityErrorAgainstTruth) {
  const std::string d = "/usr/share/doc/opencv-doc/examples/data";
  if (!fs::exists(d + "/aloeGT.png")) GTEST_SKIP() << "opencv-doc examples not installed";
  const fs::path dir = temp_dir();
  const CliRun r = furrow("match --left " + d + "/aloeL.jpg --right " + d + "/aloeR.jpg --model rectified --max 3000 "
                       "--truth-disparity " + d + "/aloeGT.png --out " + (dir / "m.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Same chain as StereoPositioning.AloeMatchesAgreeWithGroundTruthDisparity (93.1 % measured).
  EXPECT_GE(value_after(r.output, "within_1px"), 0.85) << r.output;
  EXPECT_LT(value_after(r.output, "disparity_error_median_px"), 0.6) << r.output;
  // The documented last line is still the matches line.
  EXPECT_EQ(r.output.rfind("matches="), r.output.rfind('\n', r.output.size() - 2) + 1) << r.output;
  fs::remove_all(dir);
}

TEST(MatchDepthCli, DepthCsvOnTheSyntheticFieldMatchesTheKnownDepth) {
  const fs::path dir = temp_dir();
  const furrow::synth::StereoField f = furrow::synth::make_stereo_field({});
  cv::imwrite((dir / "left.png").string(), f.left);
  cv::imwrite((dir / "right.png").string(), f.right);
  // A calibration of the ideal rectified rig: identity rotation, baseline along x.
  furrow::io::CalibrationRecord rec;
  rec.stereo = true;
  const cv::Matx33d K(f.focal_px, 0, f.principal_px.x, 0, f.focal_px, f.principal_px.y, 0, 0, 1);
  for (furrow::io::CameraRecord* c : {&rec.cam0, &rec.cam1})
    c->intrinsics = furrow::camera::Intrinsics::from_opencv(furrow::camera::Model::Pinhole, f.left.cols, f.left.rows, K,
                                                            cv::Mat::zeros(1, 5, CV_64F));
  rec.cam1.name = "right";
  rec.cam0.name = "left";
  rec.T = cv::Vec3d(-f.baseline_m, 0, 0);
  rec.rectification.P1 = cv::Matx34d(f.focal_px, 0, f.principal_px.x, 0, 0, f.focal_px, f.principal_px.y, 0, 0, 0, 1, 0);
  rec.rectification.P2 = rec.rectification.P1;
  rec.rectification.P2(0, 3) = -f.focal_px * f.baseline_m;
  rec.rectification.size = f.left.size();
  rec.rectification.R1 = rec.rectification.R2 = cv::Matx33d::eye();
  const fs::path calib = dir / "stereo.yaml";
  furrow::io::write_calibration(rec, furrow::io::Format::OpenCv, calib);

  const std::string base = "match --left " + (dir / "left.png").string() + " --right " + (dir / "right.png").string() +
                           " --model rectified --out " + (dir / "m.csv").string() + " --depth-csv " +
                           (dir / "depth.csv").string();
  const CliRun no_calib = furrow(base);
  EXPECT_NE(no_calib.exit_code, 0);
  EXPECT_NE(no_calib.output.find("--depth-csv needs --calib"), std::string::npos) << no_calib.output;

  const CliRun r = furrow(base + " --calib " + calib.string() + " --min-depth-m 0.3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "depth.csv");
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, "xl,yl,xr,yr,disparity_px,depth_m,x_m,y_m,z_m,inlier");
  std::vector<double> rel;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
    if (cols.size() != 10 || cols[9] != "1" || cols[5].empty()) continue;
    const int x = std::clamp(int(std::lround(std::stod(cols[0]))), 0, f.left.cols - 1), y = std::clamp(int(std::lround(std::stod(cols[1]))), 0, f.left.rows - 1);
    const double z_true = f.depth_m.at<float>(y, x);
    if (!std::isfinite(z_true) || f.disparity_px.at<float>(y, x) < 0.5) continue;
    rel.push_back(std::abs(std::stod(cols[5]) - z_true) / z_true);
  }
  ASSERT_GE(rel.size(), 200u);
  std::nth_element(rel.begin(), rel.begin() + long(rel.size() / 2), rel.end());
  // Core test on the same scene: relative depth median 1.5 % (row tolerance 1.5 px there, 2 px here).
  EXPECT_LT(rel[rel.size() / 2], 0.03);
  fs::remove_all(dir);
}

}  // namespace
