// Runs the real furrow executable the way a user or a script does.
#include <gtest/gtest.h>

#include "tests/app/cli_runner.h"
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using furrow::test::CliRun;
using furrow::test::run_furrow;

size_t distinct_colours(const cv::Mat& bgr) {
  std::set<int> colours;
  for (int y = 0; y < bgr.rows; y += 2)
    for (int x = 0; x < bgr.cols; x += 2) {
      const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
      colours.insert((c[0] >> 3) << 10 | (c[1] >> 3) << 5 | (c[2] >> 3));
    }
  return colours.size();
}

TEST(Cli, HelpListsTheSubcommands) {
  const CliRun r = run_furrow("--help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* sub : {"open", "demo", "screenshot", "bench"}) EXPECT_NE(r.output.find(sub), std::string::npos) << sub;
}

TEST(Cli, VersionPrintsTheProjectVersion) {
  const CliRun r = run_furrow("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find(std::string("furrow ") + FURROW_VERSION), std::string::npos) << r.output;
}

TEST(Cli, ScreenshotWritesANonBlankPngOfTheRequestedSize) {
  const fs::path out = fs::path(FURROW_TEST_OUTPUT_DIR) / "cli_workspace.png";
  fs::create_directories(out.parent_path());
  fs::remove(out);
  const CliRun r = run_furrow("screenshot --panel Workspace --out " + out.string() + " --size 900x600");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat img = cv::imread(out.string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 900);
  EXPECT_EQ(img.rows, 600);
  EXPECT_GE(distinct_colours(img), 8u) << "the screenshot looks blank";
}

TEST(Cli, ScreenshotListNamesEveryPanelAndUnknownPanelFailsInOneLine) {
  const CliRun list = run_furrow("screenshot --list");
  ASSERT_EQ(list.exit_code, 0);
  EXPECT_NE(list.output.find("Workspace\n"), std::string::npos) << list.output;
  EXPECT_NE(list.output.find("Jobs\n"), std::string::npos);
  const CliRun bad = run_furrow("screenshot --panel NoSuchPanel --out /tmp/x.png");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("no panel named 'NoSuchPanel'"), std::string::npos) << bad.output;
  EXPECT_EQ(std::count(bad.output.begin(), bad.output.end(), '\n'), 1) << bad.output;
}

// --dataset opens a named dataset in the panel before the capture: on a workspace whose first
// image set is an aisle, the Segmentation panel shows the maize rows instead (green leaves on
// brown soil, where the aisle is grey concrete), and a wrong name or a dataset the panel cannot
// show fails in one line.
TEST(Cli, ScreenshotOpensTheNamedDataset) {
  const fs::path ws = fs::path(FURROW_TEST_OUTPUT_DIR) / "cli_screenshot_dataset";
  fs::remove_all(ws);
  fs::create_directories(ws);
  ASSERT_EQ(run_furrow("synth aisle --out " + (ws / "aisle").string() + " --seed 3 --views 1 --width 320 --height 180").exit_code, 0);
  ASSERT_EQ(run_furrow("synth rows --out " + (ws / "maize").string() + " --seed 3 --views 1 --width 320 --height 180").exit_code, 0);
  {
    std::ofstream f(ws / "workspace.json");
    f << R"({"format": "furrow-workspace", "format_version": 1, "title": "t", "results": [], "datasets": [
      {"name": "aisle", "kind": "image_set", "files": ["aisle/images/000.png"], "meta": {"masks": "aisle/masks", "truth": "aisle/truth.yaml"}},
      {"name": "maize", "kind": "image_set", "files": ["maize/images/000.png"], "meta": {"masks": "maize/masks", "truth": "maize/truth.yaml"}}]})";
  }
  const auto green_share = [](const fs::path& png) {
    const cv::Mat img = cv::imread(png.string());
    if (img.empty()) return -1.0;
    int green = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
        green += c[1] > c[2] + 40 && c[1] > c[0] + 40;
      }
    return static_cast<double>(green) / static_cast<double>(img.total());
  };
  const std::string base = "screenshot --panel Segmentation --alone --size 900x600 --workspace " + ws.string();
  ASSERT_EQ(run_furrow(base + " --out " + (ws / "first.png").string()).exit_code, 0);
  const CliRun named = run_furrow(base + " --dataset maize --out " + (ws / "maize.png").string());
  ASSERT_EQ(named.exit_code, 0) << named.output;
  EXPECT_NE(named.output.find("panel Segmentation, dataset maize)"), std::string::npos) << named.output;
  const double first = green_share(ws / "first.png"), maize = green_share(ws / "maize.png");
  ASSERT_GE(first, 0);
  ASSERT_GE(maize, 0);
  EXPECT_GT(maize, first + 0.03);  // measured 0.104 against 0.055 (the aisle's road mask overlay is green too)

  const CliRun unknown = run_furrow(base + " --dataset 'no such set' --out " + (ws / "x.png").string());
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("--dataset 'no such set': the workspace has no dataset of that name"), std::string::npos) << unknown.output;
  EXPECT_EQ(std::count(unknown.output.begin(), unknown.output.end(), '\n'), 1) << unknown.output;
  const CliRun wrong = run_furrow("screenshot --panel 'Point clouds' --alone --size 900x600 --workspace " + ws.string() +
                                  " --dataset maize --out " + (ws / "x.png").string());
  EXPECT_EQ(wrong.exit_code, 1);
  EXPECT_NE(wrong.output.find("the Point clouds panel cannot show it"), std::string::npos) << wrong.output;
  EXPECT_EQ(std::count(wrong.output.begin(), wrong.output.end(), '\n'), 1) << wrong.output;
}

TEST(Cli, NoDisplaySaysHowToGetOneInsteadOfCrashing) {
  const CliRun r = run_furrow("");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("xvfb-run"), std::string::npos) << r.output;
}

TEST(Cli, BenchListsSuitesAndRejectsUnknownOnes) {
  const CliRun list = run_furrow("bench --list");
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_NE(list.output.find("io"), std::string::npos);
  const CliRun bad = run_furrow("bench no_such_suite");
  EXPECT_NE(bad.exit_code, 0);
}

}  // namespace

// The cloud commands end to end on a simulated VLP-16 scan with its camera image and truth.
TEST(Cli, CloudInfoProjectAndExtrinsicExport) {
  const fs::path dir = fs::path(FURROW_TEST_OUTPUT_DIR) / "cli_cloud";
  fs::remove_all(dir);
  ASSERT_EQ(run_furrow("synth lidar --out '" + dir.string() + "' --seed 3 --views 1").exit_code, 0);
  const std::string cloud = (dir / "cloud_000.pcd").string(), truth = (dir / "truth.yaml").string();

  const CliRun info = run_furrow("cloud info --cloud '" + cloud + "'");
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("fields=x,y,z,intensity,ring,azimuth\n"), std::string::npos) << info.output;

  // truth.yaml holds both the intrinsics and camera_from_lidar.
  const fs::path png = dir / "overlay.png";
  const CliRun proj = run_furrow("cloud project --cloud '" + cloud + "' --image '" + (dir / "image_000.png").string() +
                                 "' --intrinsics '" + truth + "' --extrinsic '" + truth + "' --out '" + png.string() + "'");
  ASSERT_EQ(proj.exit_code, 0) << proj.output;
  const size_t at = proj.output.rfind("projected=");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GT(std::stoul(proj.output.substr(at + 10)), 500u) << proj.output;
  const cv::Mat before = cv::imread((dir / "image_000.png").string()), after = cv::imread(png.string());
  ASSERT_EQ(before.size(), after.size());
  cv::Mat diff;
  cv::absdiff(before, after, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(diff > 40), 1000);

  // truth -> TF -> URDF -> JSON: each step is read back by the next one.
  const fs::path tf = dir / "ext.tf", urdf = dir / "ext.urdf", json = dir / "ext.json";
  EXPECT_EQ(run_furrow("export --in '" + truth + "' --format tf --out '" + tf.string() + "'").exit_code, 0);
  EXPECT_EQ(run_furrow("export --in '" + tf.string() + "' --format urdf --out '" + urdf.string() + "'").exit_code, 0);
  const CliRun j = run_furrow("export --in '" + urdf.string() + "' --format json --out '" + json.string() + "'");
  EXPECT_EQ(j.exit_code, 0) << j.output;
  EXPECT_TRUE(fs::exists(json));
  const CliRun wrong = run_furrow("export --in '" + tf.string() + "' --format ros --out '" + (dir / "x.yaml").string() + "'");
  EXPECT_EQ(wrong.exit_code, 1);
  EXPECT_NE(wrong.output.find("extrinsic"), std::string::npos) << wrong.output;
}

TEST(Cli, ALyingCloudHeaderIsOneErrorNamingTheFile) {
  const fs::path f = fs::path(FURROW_TEST_OUTPUT_DIR) / "lying.pcd";
  {
    std::FILE* out = std::fopen(f.c_str(), "wb");
    ASSERT_NE(out, nullptr);
    std::fputs("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000\nHEIGHT 1\nPOINTS 1000000000\nDATA binary\n"
               "123456789012", out);
    std::fclose(out);
  }
  const CliRun r = run_furrow("cloud info --cloud '" + f.string() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("lying.pcd"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
}

TEST(Cli, RowsPrintsARowPerCropRowAndANavLineAndTunePrintsBothIoUColumns) {
  const fs::path dir = fs::path(FURROW_TEST_OUTPUT_DIR) / "cli_rows";
  fs::remove_all(dir);
  const CliRun s = run_furrow("synth rows --out '" + dir.string() +
                              "' --seed 3 --offset-m 0.1,-0.05,0,0.05 --heading-deg 4,-3,0,2 --width 160 --height 90 --supersample 1");
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const CliRun r = run_furrow("rows --input '" + (dir / "images").string() + "' --factor 2G-R-B --calib '" +
                              (dir / "truth.yaml").string() + "' --csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("frame,row,u_top,v_top,u_bottom,v_bottom,lateral_m,heading_deg\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\n000,0,"), std::string::npos) << r.output;
  // Frame 000 stands 0.10 m right of the centre line, turned 4 degrees right.
  const size_t nav = r.output.find("\n000,nav,");
  ASSERT_NE(nav, std::string::npos) << r.output;
  const std::string line = r.output.substr(nav + 1, r.output.find('\n', nav + 1) - nav - 1);
  double v[6], lateral = 0, heading = 0;
  ASSERT_EQ(std::sscanf(line.c_str(), "000,nav,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &lateral, &heading), 6)
      << line;
  EXPECT_NEAR(lateral, 0.10, 0.03) << line;
  EXPECT_NEAR(heading, 4.0, 1.5) << line;

  const CliRun t = run_furrow("segment tune --images '" + (dir / "images").string() + "' --masks '" +
                              (dir / "masks").string() + "' --folds 2 --factor-only");
  ASSERT_EQ(t.exit_code, 0) << t.output;
  EXPECT_NE(t.output.find("IoU_in"), std::string::npos) << t.output;
  EXPECT_NE(t.output.find("IoU_held"), std::string::npos) << t.output;
  const size_t best = t.output.rfind("best=");
  ASSERT_NE(best, std::string::npos) << t.output;
  double iou = -1;
  char spec[64] = {};
  ASSERT_EQ(std::sscanf(t.output.c_str() + best, "best=%63s IoU=%lf", spec, &iou), 2) << t.output.substr(best);
  EXPECT_GT(iou, 0.5);  // these renders are not anti-aliased: plants and masks agree closely
  EXPECT_LE(iou, 1.0);
  EXPECT_EQ(t.output.back(), '\n');
  EXPECT_EQ(t.output.find('\n', best), t.output.size() - 1) << "best= must be the last line";
}

// The floor flags set the floor in use (straight rows, or curved with --curved), the summary says
// which floor was used, and --no-fill-rows leaves a row the mask misses unfilled.
TEST(Cli, RowsFloorFlagsAndRowFillingReachTheDetector) {
  const fs::path dir = fs::path(FURROW_TEST_OUTPUT_DIR) / "cli_rows_floor";
  fs::remove_all(dir);
  // Field 112's beds: the row right of the camera is red lettuce, which 2G-R-B does not see.
  const CliRun s = run_furrow("synth beds --out '" + dir.string() + "' --seed 112 --views 2 --width 320 --height 180 --supersample 1");
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const std::string base = "rows --input '" + (dir / "images").string() + "' --factor 2G-R-B --calib '" + (dir / "truth.yaml").string() + "'";
  const auto floor_of = [](const std::string& out, double& near_m, double& far_m, double& half_m) {
    const size_t at = out.find(", floor ");
    return at != std::string::npos && std::sscanf(out.c_str() + at, ", floor %lf-%lf m ahead and %lf m either side", &near_m, &far_m, &half_m) == 3;
  };
  double near_m = 0, far_m = 0, half_m = 0;
  const CliRun d = run_furrow(base);
  ASSERT_EQ(d.exit_code, 0) << d.output;
  ASSERT_TRUE(floor_of(d.output, near_m, far_m, half_m)) << d.output;
  EXPECT_DOUBLE_EQ(half_m, 1.75);
  EXPECT_NEAR(near_m, 0.64, 0.01) << d.output;  // truth.yaml: 0.8 m up, 30 degrees down (not 1 m, 25)
  EXPECT_NEAR(far_m, 5.38, 0.05) << d.output;   // the image's top row
  EXPECT_NE(d.output.find("navigation line in 2 (2 beside a row filled in from the pitch)"), std::string::npos) << d.output;

  const CliRun c = run_furrow(base + " --curved --depth-m 2 --half-width-m 1");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  ASSERT_TRUE(floor_of(c.output, near_m, far_m, half_m)) << c.output;
  EXPECT_DOUBLE_EQ(half_m, 1.0);
  EXPECT_NEAR(far_m - near_m, 2.0, 0.011) << c.output;

  // The flags win over the file's pose; a pose that cannot be one is refused with a warning.
  const CliRun f = run_furrow(base + " --camera-height 1.0 --tilt-deg 25");
  ASSERT_EQ(f.exit_code, 0) << f.output;
  ASSERT_TRUE(floor_of(f.output, near_m, far_m, half_m)) << f.output;
  EXPECT_NEAR(near_m, 0.95, 0.01) << f.output;
  {
    std::ifstream in(dir / "truth.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const size_t at = yaml.find("camera_height_m:");
    ASSERT_NE(at, std::string::npos);
    yaml.replace(at, yaml.find('\n', at) - at, "camera_height_m: .nan");
    std::ofstream(dir / "nan_pose.yaml") << yaml;
  }
  const CliRun bad = run_furrow("rows --input '" + (dir / "images").string() + "' --factor 2G-R-B --calib '" +
                                (dir / "nan_pose.yaml").string() + "'");
  ASSERT_EQ(bad.exit_code, 0) << bad.output;
  EXPECT_NE(bad.output.find("not a camera over the floor"), std::string::npos) << bad.output;
  ASSERT_TRUE(floor_of(bad.output, near_m, far_m, half_m)) << bad.output;
  EXPECT_NEAR(near_m, 0.95, 0.01) << bad.output;  // 1 m, 25 degrees

  const CliRun n = run_furrow(base + " --no-fill-rows");
  ASSERT_EQ(n.exit_code, 0) << n.output;
  EXPECT_NE(n.output.find("navigation line in 0,"), std::string::npos) << n.output;
  EXPECT_NE(n.output.find("a row is missing"), std::string::npos) << n.output;
}

// Bent rows from the CLI: the offset and heading asked for are from the bent centre line where the
// view is, 20 m along a 0.03 /m bend (the rows there have moved 6 m and turned 31 degrees);
// truth.yaml gives them back with the rendered world pose beside them, and `rows --curved`
// measures the same.
TEST(Cli, SynthBentRowsAndCurvedRowsAgreeOnTheTruth) {
  const fs::path dir = fs::path(FURROW_TEST_OUTPUT_DIR) / "cli_bent_rows";
  fs::remove_all(dir);
  const CliRun s = run_furrow("synth rows --out '" + dir.string() +
                              "' --seed 5 --offset-m 0.1 --heading-deg 3 --along-m 20 --width 320 --height 180 "
                              "--curvature-per-m 0.03");
  ASSERT_EQ(s.exit_code, 0) << s.output;
  cv::FileStorage truth((dir / "truth.yaml").string(), cv::FileStorage::READ);
  EXPECT_DOUBLE_EQ(static_cast<double>(truth["curvature_per_m"]), 0.03);
  const cv::FileNode img = truth["images"][0];
  const double lateral = static_cast<double>(img["lateral_offset_m"]), heading = static_cast<double>(img["heading_deg"]);
  EXPECT_NEAR(lateral, 0.1, 1e-6);
  EXPECT_NEAR(heading, 3.0, 1e-5);
  // The camera stands 0.1 m off the line along its normal: from the line's point at y_line, at
  // world y = y_line - 0.1 sin(theta) (along_m), x = 0.015 y_line^2 + 0.1 cos(theta).
  const double along = static_cast<double>(img["along_m"]);
  EXPECT_GT(along, 19.9);
  const double y_line = along + 0.1 * std::sin(std::atan(0.03 * along)), theta = std::atan(0.03 * y_line);
  EXPECT_NEAR(static_cast<double>(img["camera_x_m"]), 0.015 * y_line * y_line + 0.1 * std::cos(theta), 0.002);
  EXPECT_NEAR(static_cast<double>(img["camera_heading_deg"]), 3.0 + theta * 180 / 3.14159265358979323846, 0.01);
  const CliRun r = run_furrow("rows --input '" + (dir / "images").string() + "' --factor 2G-R-B --calib '" +
                              (dir / "truth.yaml").string() + "' --curved --csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const size_t nav = r.output.find("\n000,nav,");
  ASSERT_NE(nav, std::string::npos) << r.output;
  double v[4], lat = 0, head = 0;
  ASSERT_EQ(std::sscanf(r.output.c_str() + nav + 1, "000,nav,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &lat, &head), 6);
  EXPECT_NEAR(lat, lateral, 0.02) << r.output;
  EXPECT_NEAR(head, heading, 1.0) << r.output;
  // Without --curved the file's bend is pointed out.
  const CliRun straight = run_furrow("rows --input '" + (dir / "images").string() + "' --factor 2G-R-B --calib '" +
                                     (dir / "truth.yaml").string() + "'");
  EXPECT_NE(straight.output.find("--curved fits the bend"), std::string::npos) << straight.output;
  // The aisle has no rows to bend.
  EXPECT_NE(run_furrow("synth aisle --out '" + (dir / "aisle").string() + "' --curvature-per-m 0.03").exit_code, 0);
}

TEST(Cli, SynthAlongMovesTheViewsAlongTheSameField) {
  // Same seed and poses, 20 m further on: the same field's other plants (a split where only the
  // light need change), recorded in truth.yaml.
  const fs::path dir = fs::path(FURROW_TEST_OUTPUT_DIR) / "cli_along";
  fs::remove_all(dir);
  const std::string common = " --seed 3 --offset-m 0.05 --heading-deg 2 --width 64 --height 48 --supersample 1";
  ASSERT_EQ(run_furrow("synth beds --out '" + (dir / "a").string() + "'" + common).exit_code, 0);
  const CliRun s = run_furrow("synth beds --out '" + (dir / "b").string() + "'" + common + " --along-m 20");
  ASSERT_EQ(s.exit_code, 0) << s.output;
  cv::FileStorage a((dir / "a" / "truth.yaml").string(), cv::FileStorage::READ), b((dir / "b" / "truth.yaml").string(),
                                                                                   cv::FileStorage::READ);
  const double along_a = static_cast<double>(a["images"][0]["along_m"]), along_b = static_cast<double>(b["images"][0]["along_m"]);
  EXPECT_NEAR(along_b - along_a, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(static_cast<double>(b["images"][0]["lateral_offset_m"]), 0.05);
  const cv::Mat ia = cv::imread((dir / "a" / "images" / "000.png").string()), ib = cv::imread((dir / "b" / "images" / "000.png").string());
  ASSERT_FALSE(ia.empty());
  ASSERT_EQ(ia.size(), ib.size());
  EXPECT_GT(cv::norm(ia, ib, cv::NORM_L1), 0.0);
}
