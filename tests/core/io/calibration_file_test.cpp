// Calibration files: every format round-trips, OpenCV's own sample file reads, ROS's parser reads our export.
#include "core/io/calibration_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/calib3d.hpp>

#include "core/util/error.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;

fs::path out_dir(const std::string& name) {
  fs::path d = fs::path(FURROW_TEST_OUTPUT_DIR) / ("io-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

io::CalibrationRecord mono_record(camera::Model model = camera::Model::Pinhole) {
  io::CalibrationRecord r;
  r.board = {9, 6, 0.025};
  camera::Intrinsics& in = r.cam0.intrinsics;
  in.model = model;
  in.width = 640;
  in.height = 480;
  in.fx = 535.5;
  in.fy = 536.25;
  in.cx = 342.125;
  in.cy = 235.5;
  in.dist = {-0.265, -0.0467, 0.00183, -0.000315, model == camera::Model::Fisheye ? 0.0 : 0.252};
  r.cam0.sigma = in;
  r.cam0.sigma.fx = 0.93, r.cam0.sigma.fy = 0.91, r.cam0.sigma.cx = 0.51, r.cam0.sigma.cy = 0.47;
  r.cam0.sigma.dist = {0.01, 0.2, 0.0002, 0.0001, model == camera::Model::Fisheye ? 0.0 : 0.5};
  r.pixel_rms = 0.4088;
  r.frames = 2;
  r.rejection_threshold_px = 1.5;
  r.views = {{"left01.jpg", 0.19, true, "", {0.1, 0.2, 0.3}, {-0.07, -0.1, 0.4}},
             {"left02.jpg", 1.22, true, "", {0.4, 0.6, -1.3}, {-0.05, 0.08, 0.35}},
             {"left03.jpg", 3.5, false, "rejected: 3.50 px > threshold 1.50 px", {}, {}}};
  r.warnings = {"view 'left02.jpg' has 1.22 px RMS"};
  return r;
}

io::CalibrationRecord stereo_record() {
  io::CalibrationRecord r = mono_record();
  r.stereo = true;
  r.cam0.name = "left";
  r.cam1 = r.cam0;
  r.cam1.name = "right";
  r.cam1.intrinsics.width = 800;
  r.cam1.intrinsics.height = 600;
  r.cam1.intrinsics.fx = 720.5;
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.003), r.R);
  r.T = cv::Vec3d(-0.0836, 0.0012, -0.0004);
  r.T_sigma_m = cv::Vec3d(1e-4, 2e-4, 3e-4);
  r.baseline_sigma_m = 9e-5;
  r.E = cv::Matx33d(0, 1, 2, 3, 4, 5, 6, 7, 8);
  r.F = cv::Matx33d(1, 0, 0, 0, 1, 0, 0, 0, 1) * 1e-3;
  r.rectification.R1 = cv::Matx33d::eye();
  r.rectification.R2 = r.R.t();
  r.rectification.P1 = cv::Matx34d(530, 0, 320, 0, 0, 530, 240, 0, 0, 0, 1, 0);
  r.rectification.P2 = cv::Matx34d(530, 0, 320, -44.3, 0, 530, 240, 0, 0, 0, 1, 0);
  r.rectification.Q = cv::Matx44d(1, 0, 0, -320, 0, 1, 0, -240, 0, 0, 0, 530, 0, 0, 11.96, 0);
  r.rectification.size = {640, 480};
  r.cam0.rectification = r.rectification.R1;
  r.cam0.projection = r.rectification.P1;
  r.cam1.rectification = r.rectification.R2;
  r.cam1.projection = r.rectification.P2;
  r.views = {{"left01.jpg", 0.3, true, "", {}, {}}, {"left02.jpg", 0.5, true, "", {}, {}}};
  return r;
}

void expect_intrinsics(const camera::Intrinsics& a, const camera::Intrinsics& b, bool with_k3 = true) {
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_DOUBLE_EQ(a.fx, b.fx);
  EXPECT_DOUBLE_EQ(a.fy, b.fy);
  EXPECT_DOUBLE_EQ(a.cx, b.cx);
  EXPECT_DOUBLE_EQ(a.cy, b.cy);
  for (size_t i = 0; i < (with_k3 ? 5u : 4u); ++i) EXPECT_DOUBLE_EQ(a.dist[i], b.dist[i]) << "coefficient " << i;
}

TEST(CalibrationFile, OpenCvMonoRoundTripsInYamlXmlAndJson) {
  const fs::path d = out_dir("opencv-mono");
  const io::CalibrationRecord r = mono_record();
  for (const char* ext : {".yaml", ".yml", ".xml", ".json"}) {
    const fs::path p = d / (std::string("mono") + ext);
    io::write_calibration(r, io::Format::OpenCv, p);
    const io::CalibrationRecord b = io::read_calibration(p);
    SCOPED_TRACE(ext);
    EXPECT_FALSE(b.stereo);
    expect_intrinsics(b.cam0.intrinsics, r.cam0.intrinsics);
    EXPECT_DOUBLE_EQ(b.cam0.sigma.fx, 0.93);
    EXPECT_DOUBLE_EQ(b.cam0.sigma.dist[4], 0.5);
    EXPECT_DOUBLE_EQ(b.pixel_rms, 0.4088);
    EXPECT_EQ(b.frames, 2);
    EXPECT_EQ(b.board.cols, 9);
    EXPECT_DOUBLE_EQ(b.board.square_size_m, 0.025);
    ASSERT_EQ(b.views.size(), 3u);
    EXPECT_EQ(b.views[1].name, "left02.jpg");
    EXPECT_DOUBLE_EQ(b.views[1].pixel_rms, 1.22);
    EXPECT_DOUBLE_EQ(b.views[1].rvec_camera_from_board[2], -1.3);
    EXPECT_FALSE(b.views[2].used);
    EXPECT_EQ(b.views[2].exclusion, "rejected: 3.50 px > threshold 1.50 px");
    EXPECT_EQ(b.warnings, r.warnings);
  }
}

TEST(CalibrationFile, OpenCvStereoUsesSampleKeysAndRoundTrips) {
  const fs::path p = out_dir("opencv-stereo") / "stereo.yaml";
  const io::CalibrationRecord r = stereo_record();
  io::write_calibration(r, io::Format::OpenCv, p);
  cv::FileStorage fs(p.string(), cv::FileStorage::READ);  // the names OpenCV's stereo_calib sample writes
  for (const char* key : {"M1", "D1", "M2", "D2", "R", "T", "E", "F", "R1", "R2", "P1", "P2", "Q", "rms"})
    EXPECT_FALSE(fs[key].empty()) << key;
  const io::CalibrationRecord b = io::read_calibration(p);
  EXPECT_TRUE(b.stereo);
  expect_intrinsics(b.cam1.intrinsics, r.cam1.intrinsics);
  EXPECT_LT(cv::norm(b.R, r.R), 1e-15);
  EXPECT_LT(cv::norm(b.T - r.T), 1e-15);
  EXPECT_LT(cv::norm(b.rectification.P2, r.rectification.P2), 1e-12);
  EXPECT_LT(cv::norm(b.rectification.Q, r.rectification.Q), 1e-12);
  EXPECT_DOUBLE_EQ(b.baseline_sigma_m, 9e-5);
}

TEST(CalibrationFile, ReadsOpenCvsPublishedSampleResult) {
  const fs::path p = "/usr/share/doc/opencv-doc/examples/data/left_intrinsics.yml";
  if (!fs::exists(p)) GTEST_SKIP() << "opencv-doc is not installed";
  const io::CalibrationRecord r = io::read_calibration(p);
  EXPECT_NEAR(r.cam0.intrinsics.fx, 535.9157, 1e-3);
  EXPECT_NEAR(r.cam0.intrinsics.dist[4], 0.2384, 1e-4);
  EXPECT_EQ(r.frames, 13);
  EXPECT_NEAR(r.pixel_rms, 0.3926, 1e-4);
  EXPECT_EQ(r.views.size(), 13u);
}

TEST(CalibrationFile, RosKalibrAndJsonRoundTrip) {
  const fs::path d = out_dir("others");
  const io::CalibrationRecord r = mono_record();
  io::write_calibration(r, io::Format::Ros, d / "ros.yaml");
  expect_intrinsics(io::read_calibration(d / "ros.yaml").cam0.intrinsics, r.cam0.intrinsics);
  const io::WriteReport k = io::write_calibration(r, io::Format::Kalibr, d / "kalibr.yaml");
  ASSERT_EQ(k.notes.size(), 1u);  // k3 cannot be expressed in radtan
  expect_intrinsics(io::read_calibration(d / "kalibr.yaml").cam0.intrinsics, r.cam0.intrinsics, /*with_k3=*/false);
  io::write_calibration(r, io::Format::Json, d / "c.json");
  const io::CalibrationRecord j = io::read_calibration(d / "c.json");
  expect_intrinsics(j.cam0.intrinsics, r.cam0.intrinsics);
  EXPECT_DOUBLE_EQ(j.cam0.sigma.cy, 0.47);
  EXPECT_EQ(j.views.size(), 3u);

  const io::CalibrationRecord f = mono_record(camera::Model::Fisheye);
  io::write_calibration(f, io::Format::Ros, d / "fisheye-ros.yaml");
  expect_intrinsics(io::read_calibration(d / "fisheye-ros.yaml").cam0.intrinsics, f.cam0.intrinsics);
  io::write_calibration(f, io::Format::Kalibr, d / "fisheye-kalibr.yaml");
  expect_intrinsics(io::read_calibration(d / "fisheye-kalibr.yaml").cam0.intrinsics, f.cam0.intrinsics);

  const io::CalibrationRecord s = stereo_record();
  io::write_calibration(s, io::Format::Kalibr, d / "camchain.yaml");
  const io::CalibrationRecord ks = io::read_calibration(d / "camchain.yaml");
  EXPECT_TRUE(ks.stereo);
  EXPECT_LT(cv::norm(ks.R, s.R), 1e-15);
  EXPECT_LT(cv::norm(ks.T - s.T), 1e-15);
  expect_intrinsics(ks.cam1.intrinsics, s.cam1.intrinsics, false);
  io::write_calibration(s, io::Format::Json, d / "stereo.json");
  const io::CalibrationRecord js = io::read_calibration(d / "stereo.json");
  EXPECT_LT(cv::norm(js.rectification.P2, s.rectification.P2), 1e-12);
  EXPECT_EQ(js.rectification.size, cv::Size(640, 480));
  const io::WriteReport rs = io::write_calibration(s, io::Format::Ros, d / "stereo-ros.yaml");
  ASSERT_EQ(rs.files.size(), 2u);
  const io::CalibrationRecord right = io::read_calibration(rs.files[1]);
  expect_intrinsics(right.cam0.intrinsics, s.cam1.intrinsics);
  EXPECT_LT(cv::norm(right.cam0.projection, s.rectification.P2), 1e-12);
}

TEST(CalibrationFile, BadInputGivesOneClearError) {
  const fs::path d = out_dir("bad");
  { std::ofstream(d / "junk.yaml") << "hello: world\n"; }
  EXPECT_THROW(io::read_calibration(d / "junk.yaml"), Error);
  EXPECT_THROW(io::read_calibration(d / "missing.yaml"), Error);
  EXPECT_THROW(io::write_calibration(mono_record(), io::Format::OpenCv, d / "x.txt"), Error);
  EXPECT_THROW(io::format_from_name("matlab"), Error);
}

// ROS's own parser (python3-camera-calibration-parsers) reads the export with the same numbers.
TEST(CalibrationFile, RosCameraCalibrationParsersReadsTheExport) {
  if (std::system("/usr/bin/python3 -c 'import camera_calibration_parsers' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-camera-calibration-parsers is not installed";
  const fs::path d = out_dir("ros-parser");
  const io::CalibrationRecord r = mono_record();
  io::write_calibration(r, io::Format::Ros, d / "camera.yaml");
  const fs::path script = d / "check.py";
  {
    std::ofstream s(script);
    s << "import sys, camera_calibration_parsers as c\n"
         "name, info = c.readCalibration(sys.argv[1])\n"
         "ok = info.width == 640 and info.height == 480 and abs(info.K[0] - 535.5) < 1e-9 and abs(info.K[4] - 536.25) < 1e-9\n"
         "ok = ok and abs(info.K[2] - 342.125) < 1e-9 and len(info.D) == 5 and abs(info.D[4] - 0.252) < 1e-12\n"
         "ok = ok and info.distortion_model == 'plumb_bob' and abs(info.P[0] - 535.5) < 1e-9\n"
         "print(name, info.width, info.height, list(info.K), list(info.D))\n"
         "sys.exit(0 if ok else 1)\n";
  }
  const std::string cmd = "/usr/bin/python3 " + script.string() + " " + (d / "camera.yaml").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

}  // namespace
}  // namespace furrow
