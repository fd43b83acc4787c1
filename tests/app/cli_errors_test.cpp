// The furrow executable reports a refused input as one line "furrow: <message>" and exit 1.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/io/atomic_file.h"
#include "core/util/spawn.h"

namespace fs = std::filesystem;

namespace {

TEST(CliErrors, ImpossibleCalibrationIsRefusedInOneLineAndNotExported) {
  const fs::path d = fs::temp_directory_path() / ("furrow-cli-errors-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  // fx = -5 and a 0 x -4 image (the file of issue 8).
  std::ofstream(d / "bad.yaml") << "%YAML:1.0\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                                   "   data: [ -5, 0, 1, 0, 10, 1, 0, 0, 1 ]\ndistortion_coefficients: !!opencv-matrix\n"
                                   "   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0, 0, 0, 0, 0 ]\nimage_width: 0\nimage_height: -4\n";
  const int rc = furrow::run_program({FURROW_BINARY, "export", "--in", (d / "bad.yaml").string(), "--format", "ros", "--out",
                                      (d / "out.yaml").string()},
                                     {.stdout_path = d / "log", .stderr_to_stdout = true});
  const std::string log = furrow::io::read_file(d / "log");
  EXPECT_EQ(rc, 1) << log;
  EXPECT_FALSE(fs::exists(d / "out.yaml")) << "an impossible calibration was exported";
  EXPECT_EQ(log.rfind("furrow: ", 0), 0u) << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
  EXPECT_NE(log.find((d / "bad.yaml").string()), std::string::npos) << log;
  EXPECT_NE(log.find("image size 0x-4"), std::string::npos) << log;
  fs::remove_all(d);
}

}  // namespace
