// Calibration imports refuse what a robot would trip on: each test feeds a file (written out here,
// not produced by Furrow's writers) that violates exactly one rule and expects a furrow::Error naming
// the file and the offending value. The unmodified bases read, so each mutation is the only fault.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/io/calibration_check.h"
#include "core/io/calibration_file.h"
#include "core/util/error.h"

namespace furrow {
namespace {

namespace fs = std::filesystem;

fs::path dir() {
  const fs::path d = fs::path(FURROW_TEST_OUTPUT_DIR) / "io-import-check";
  fs::create_directories(d);
  return d;
}

// Replaces the one occurrence of `from` (the test fails if it is not exactly one).
std::string with(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the base";
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' is ambiguous";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = dir() / name;
  std::ofstream(p) << text;
  return p;
}

// Reads `text` as file `name`; expects a refusal whose message names the file and holds `needle`.
void expect_refused(const std::string& name, const std::string& text, const std::string& needle) {
  const fs::path p = write(name, text);
  try {
    io::read_calibration(p);
    ADD_FAILURE() << name << " was accepted; expected a refusal mentioning '" << needle << "'";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(p.string()), std::string::npos) << "the message does not name the file: " << m;
    EXPECT_NE(m.find(needle), std::string::npos) << "expected '" << needle << "' in: " << m;
  }
}

const std::string kRos =
    "image_width: 640\n"
    "image_height: 480\n"
    "camera_name: narrow\n"
    "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [500, 0, 320, 0, 510, 240, 0, 0, 1]\n"
    "distortion_model: plumb_bob\n"
    "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [-0.25, 0.07, 0.001, -0.002, 0.01]\n"
    "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
    "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [500, 0, 320, 0, 0, 510, 240, 0, 0, 0, 1, 0]\n";

const std::string kOpenCvMono =
    "%YAML:1.0\n"
    "image_width: 640\n"
    "image_height: 480\n"
    "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 510., 240., 0., 0., 1. ]\n"
    "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n   data: [ -0.25, 0.07, 0.001, -0.002, 0.01 ]\n";

const std::string kOpenCvStereo =
    "%YAML:1.0\n"
    "image_width: 640\n"
    "image_height: 480\n"
    "M1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 510., 240., 0., 0., 1. ]\n"
    "D1: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ -0.25, 0.07, 0.001, -0.002, 0.01 ]\n"
    "M2: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 505., 0., 318., 0., 505., 242., 0., 0., 1. ]\n"
    "D2: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ -0.24, 0.06, 0.002, -0.001, 0.02 ]\n"
    "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 0.8, -0.6, 0., 0.6, 0.8, 0., 0., 0., 1. ]\n"
    "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.12, 0.001, 0.002 ]\n";

const std::string kKalibr =
    "cam0:\n"
    "  camera_model: pinhole\n"
    "  intrinsics: [500, 510, 320, 240]\n"
    "  distortion_model: radtan\n"
    "  distortion_coeffs: [-0.25, 0.07, 0.001, -0.002]\n"
    "  resolution: [640, 480]\n"
    "cam1:\n"
    "  T_cn_cnm1:\n"
    "  - [0.8, -0.6, 0.0, -0.12]\n"
    "  - [0.6, 0.8, 0.0, 0.001]\n"
    "  - [0.0, 0.0, 1.0, 0.002]\n"
    "  - [0.0, 0.0, 0.0, 1.0]\n"
    "  camera_model: pinhole\n"
    "  intrinsics: [505, 505, 318, 242]\n"
    "  distortion_model: radtan\n"
    "  distortion_coeffs: [-0.24, 0.06, 0.002, -0.001]\n"
    "  resolution: [640, 480]\n";

const std::string kJson = R"({
  "format": "furrow-calibration", "version": 1, "kind": "mono",
  "board": {"cols": 9, "rows": 6, "square_size_m": 0.025},
  "cameras": [{"name": "camera", "model": "pinhole", "width_px": 640, "height_px": 480,
               "intrinsics": {"fx_px": 500.0, "fy_px": 510.0, "cx_px": 320.0, "cy_px": 240.0,
                              "distortion": [-0.25, 0.07, 0.001, -0.002, 0.01]}}],
  "pixel_rms": 0.3, "frames": 12, "views": []
})";

TEST(CalibrationImportCheck, TheBasesRead) {
  const io::CalibrationRecord ros = io::read_calibration(write("base-ros.yaml", kRos));
  EXPECT_EQ(ros.cam0.intrinsics.fx, 500);
  EXPECT_EQ(ros.cam0.intrinsics.dist[4], 0.01);
  const io::CalibrationRecord mono = io::read_calibration(write("base-opencv.yaml", kOpenCvMono));
  EXPECT_EQ(mono.cam0.intrinsics.cy, 240);
  const io::CalibrationRecord stereo = io::read_calibration(write("base-stereo.yaml", kOpenCvStereo));
  EXPECT_TRUE(stereo.stereo);
  EXPECT_EQ(stereo.R(0, 1), -0.6);
  const io::CalibrationRecord kalibr = io::read_calibration(write("base-kalibr.yaml", kKalibr));
  EXPECT_EQ(kalibr.T[0], -0.12);
  const io::CalibrationRecord json = io::read_calibration(write("base.json", kJson));
  EXPECT_EQ(json.cam0.intrinsics.fy, 510);
}

// The acceptance check's file: fx < 0 and a 0 x -4 image.
TEST(CalibrationImportCheck, ImpossibleImageSizeIsRefused) {
  expect_refused("size-zero.yaml", with(kOpenCvMono, "image_width: 640", "image_width: 0"), "image size 0x480");
  expect_refused("size-negative-ros.yaml", with(kRos, "image_height: 480", "image_height: -4"), "image size 640x-4");
  expect_refused("size-huge-kalibr.yaml", with(kKalibr, "resolution: [640, 480]\ncam1", "resolution: [640, 100000]\ncam1"),
                 "image size 640x100000");
  expect_refused("size-zero.json", with(kJson, "\"width_px\": 640", "\"width_px\": 0"), "image size 0x480");
}

TEST(CalibrationImportCheck, NonPositiveFocalLengthIsRefused) {
  expect_refused("fx-negative.yaml", with(kOpenCvMono, "500., 0., 320.", "-5., 0., 320."), "fx = -5");
  expect_refused("fy-zero-ros.yaml", with(kRos, "0, 510, 240, 0, 0, 1]", "0, 0, 240, 0, 0, 1]"), "fy = 0");
  expect_refused("fx-negative-kalibr.yaml", with(kKalibr, "[500, 510, 320, 240]", "[-500, 510, 320, 240]"), "fx = -500");
  expect_refused("fx-negative.json", with(kJson, "\"fx_px\": 500.0", "\"fx_px\": -1.5"), "fx = -1.5");
  expect_refused("p-focal-ros.yaml", with(kRos, "[500, 0, 320, 0, 0, 510", "[-500, 0, 320, 0, 0, 510"), "projection matrix");
}

TEST(CalibrationImportCheck, NonFiniteValuesAreRefused) {
  expect_refused("nan-cx-ros.yaml", with(kRos, "500, 0, 320, 0, 510", "500, 0, .nan, 0, 510"), "camera_matrix.data[2]");
  expect_refused("inf-k1-opencv.yaml", with(kOpenCvMono, "-0.25, 0.07, 0.001, -0.002, 0.01", "-0.25, .inf, 0.001, -0.002, 0.01"),
                 "distortion coefficient 1");
  expect_refused("nan-t-stereo.yaml", with(kOpenCvStereo, "[ -0.12, 0.001, 0.002 ]", "[ -0.12, .nan, 0.002 ]"), "T[1]");
  expect_refused("inf-t-kalibr.yaml", with(kKalibr, "-0.12]", "inf]"), "T_cn_cnm1[0][3]");
  expect_refused("null-fx.json", with(kJson, "\"fx_px\": 500.0", "\"fx_px\": null"), "cameras[0].intrinsics.fx_px");
}

TEST(CalibrationImportCheck, PrincipalPointFarOutsideTheImageIsRefused) {
  // 10 % margin: cx in [-64, 704] for a 640 px wide image, cy in [-48, 528] for 480 px.
  EXPECT_NO_THROW(io::read_calibration(write("cx-in-margin.yaml", with(kOpenCvMono, "0., 320., 0.", "0., 700., 0."))));
  expect_refused("cx-outside.yaml", with(kOpenCvMono, "0., 320., 0.", "0., 710., 0."), "cx = 710");
  expect_refused("cy-outside-ros.yaml", with(kRos, "510, 240, 0, 0, 1]", "510, -50, 0, 0, 1]"), "cy = -50");
  expect_refused("cx-outside-kalibr.yaml", with(kKalibr, "[500, 510, 320, 240]", "[500, 510, 3200, 240]"), "cx = 3200");
}

TEST(CalibrationImportCheck, UnknownDistortionModelIsRefused) {
  expect_refused("model-ros.yaml", with(kRos, "distortion_model: plumb_bob", "distortion_model: fov"), "'fov'");
  expect_refused("model-opencv.yaml", with(kOpenCvMono, "image_width: 640\n", "camera_model: omnidir\nimage_width: 640\n"),
                 "camera_model is 'omnidir'");
  expect_refused("model-kalibr.yaml", with(kKalibr, "distortion_model: radtan\n  distortion_coeffs: [-0.25", "distortion_model: fov\n  distortion_coeffs: [-0.25"),
                 "'fov'");
  expect_refused("model.json", with(kJson, "\"model\": \"pinhole\"", "\"model\": \"omnidir\""), "'omnidir'");
}

TEST(CalibrationImportCheck, WrongDistortionCoefficientCountIsRefused) {
  expect_refused("count-ros.yaml", with(kRos, "cols: 5\n  data: [-0.25, 0.07, 0.001, -0.002, 0.01]", "cols: 4\n  data: [-0.25, 0.07, 0.001, -0.002]"),
                 "holds 4 numbers, expected 5");
  expect_refused("count-fisheye-ros.yaml", with(kRos, "distortion_model: plumb_bob", "distortion_model: equidistant"),
                 "holds 5 numbers, expected 4");
  expect_refused("count-opencv.yaml", with(kOpenCvMono, "rows: 5\n   cols: 1\n   dt: d\n   data: [ -0.25, 0.07, 0.001, -0.002, 0.01 ]",
                                           "rows: 3\n   cols: 1\n   dt: d\n   data: [ -0.25, 0.07, 0.001 ]"),
                 "holds 3 coefficients");
  expect_refused("count-kalibr.yaml", with(kKalibr, "[-0.25, 0.07, 0.001, -0.002]", "[-0.25, 0.07, 0.001]"), "holds 3 coefficients");
  expect_refused("count.json", with(kJson, "[-0.25, 0.07, 0.001, -0.002, 0.01]", "[-0.25, 0.07]"), "holds 2 coefficients");
  // An OpenCV 8-coefficient (rational) vector with k4 != 0 cannot be held by k1 k2 p1 p2 k3.
  expect_refused("rational-opencv.yaml", with(kOpenCvMono, "rows: 5\n   cols: 1\n   dt: d\n   data: [ -0.25, 0.07, 0.001, -0.002, 0.01 ]",
                                              "rows: 8\n   cols: 1\n   dt: d\n   data: [ -0.25, 0.07, 0.001, -0.002, 0.01, 0.3, 0., 0. ]"),
                 "coefficient 5");
}

// ROS rational_polynomial: all 8 coefficients are read; k4..k6 != 0 is refused, never truncated.
TEST(CalibrationImportCheck, RosRationalPolynomialIsReadWholeOrRefused) {
  const std::string rational =
      with(with(kRos, "distortion_model: plumb_bob", "distortion_model: rational_polynomial"),
           "cols: 5\n  data: [-0.25, 0.07, 0.001, -0.002, 0.01]", "cols: 8\n  data: [-0.25, 0.07, 0.001, -0.002, 0.01, 0, 0, 0]");
  const io::CalibrationRecord r = io::read_calibration(write("rational-zero.yaml", rational));
  const std::array<double, 5> expected{-0.25, 0.07, 0.001, -0.002, 0.01};
  EXPECT_EQ(r.cam0.intrinsics.dist, expected);
  EXPECT_EQ(r.cam0.intrinsics.model, camera::Model::Pinhole);
  expect_refused("rational-k5.yaml", with(rational, "0.01, 0, 0, 0]", "0.01, 0, 0.5, 0]"), "k5 = 0.5");
  expect_refused("rational-short.yaml", with(rational, "0.01, 0, 0, 0]", "0.01]"), "holds 5 numbers, expected 8");
}

TEST(CalibrationImportCheck, RotationsThatAreNotOrthonormalAreRefused) {
  // Tolerance 1e-3: a matrix rounded to 5 decimals passes, a 1 % scale or a reflection does not.
  EXPECT_NO_THROW(io::read_calibration(write("r-rounded.yaml", with(kOpenCvStereo, "0.8, -0.6, 0.,", "0.80001, -0.6, 0.,"))));
  expect_refused("r-scaled.yaml", with(kOpenCvStereo, "0.8, -0.6, 0., 0.6, 0.8, 0., 0., 0., 1.", "0.808, -0.606, 0., 0.606, 0.808, 0., 0., 0., 1.01"),
                 "stereo rotation R");
  expect_refused("r-reflection.yaml", with(kOpenCvStereo, "0.6, 0.8, 0., 0., 0., 1. ]", "0.6, 0.8, 0., 0., 0., -1. ]"), "(a reflection)");
  expect_refused("r-kalibr.yaml", with(kKalibr, "[0.0, 0.0, 1.0, 0.002]", "[0.0, 0.0, 2.0, 0.002]"), "is not a rotation");
  expect_refused("rect-ros.yaml", with(kRos, "data: [1, 0, 0, 0, 1, 0, 0, 0, 1]", "data: [1, 0, 0, 0, 1, 0, 0, 0.5, 1]"),
                 "rectification matrix is not a rotation");
}

TEST(CalibrationImportCheck, ZeroBaselineIsRefused) {
  expect_refused("t-zero.yaml", with(kOpenCvStereo, "[ -0.12, 0.001, 0.002 ]", "[ 0., 0., 0. ]"), "translation T is zero");
}

// Hostile structure: a matrix header promising more numbers than present is refused before OpenCV
// allocates rows x cols, and a wrong type names the key rather than reading as 0.
TEST(CalibrationImportCheck, HostileStructureNamesTheKey) {
  expect_refused("huge-matrix.yaml", with(kOpenCvMono, "rows: 3\n   cols: 3", "rows: 100000\n   cols: 100000"),
                 "camera_matrix says 100000x100000 but holds 9 numbers");
  expect_refused("width-text.yaml", with(kOpenCvMono, "image_width: 640", "image_width: wide"), "image_width must be an integer");
  expect_refused("width-text-ros.yaml", with(kRos, "image_width: 640", "image_width: [1, 2]"), "image_width must be a single value");
  expect_refused("no-k.json", with(kJson, "\"intrinsics\"", "\"intrinsic\""), "has no key \"intrinsics\"");
  expect_refused("syntax.json", kJson.substr(0, 80), "is not valid JSON");
}

// Found by fuzzing decode_calibration: OpenCV 4.6's XML reader crashed (SEGV) on these bytes.
TEST(CalibrationImportCheck, EmbeddedNulBytesAreRefusedBeforeOpenCvParses) {
  const char bytes[] = "<?xml version=\0\0\0\0\0\0\0\0\"1oarobchig6<: \"g\x91\x8d\x9a\xfd\0\0iba";
  const std::string crash(bytes, sizeof bytes - 1);  // the 48 bytes libFuzzer saved
  try {
    io::decode_calibration(crash, "crash.xml");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'crash.xml' holds NUL bytes at offset 14"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace furrow
