// GA-BP learned mapping: deterministic, curves of the right length, honest comparison with pinhole.
#include "core/calib/learned_mapping.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/board/detect.h"

#include "tests/core/calib/synthetic_views.h"

namespace furrow {
namespace {

const board::Chessboard kBoard{9, 6, 0.04};

TEST(LearnedMapping, GaBpIsDeterministicAndComparedWithPinhole) {
  const camera::Intrinsics truth = test::truth_pinhole();
  std::vector<test::SyntheticPose> poses;
  const auto views = test::synthetic_views(truth, kBoard, 1, 0.1, 61, 35, &poses);
  calib::GaBpOptions o;
  o.seed = 7;
  const calib::GaBpResult a = calib::compare_learned_mapping(kBoard, views[0], truth, o);
  const calib::GaBpResult b = calib::compare_learned_mapping(kBoard, views[0], truth, o);
  EXPECT_EQ(a.gabp_genes, b.gabp_genes);
  EXPECT_EQ(a.bp_sse_mm2, b.bp_sse_mm2);
  ASSERT_EQ(a.bp_sse_mm2.size(), 500u);
  ASSERT_EQ(a.gabp_sse_mm2.size(), 500u);
  ASSERT_EQ(a.ga_best_sse_mm2.size(), 100u);
  EXPECT_EQ(a.gabp_genes.size(), 27u);  // eq. 13: 2*5 + 5*2 + 5 + 2
  EXPECT_EQ(a.train_points + a.test_points, 54);
  // The GA's elitism never loses its best; BP lowers the training error from both starts.
  for (size_t i = 1; i < a.ga_best_sse_mm2.size(); ++i) EXPECT_LE(a.ga_best_sse_mm2[i], a.ga_best_sse_mm2[i - 1] + 1e-9);
  EXPECT_LT(a.bp_sse_mm2.back(), a.bp_sse_mm2.front());
  EXPECT_LT(a.gabp_sse_mm2.back(), a.gabp_sse_mm2.front());
  // Pinhole with the true model and 0.1 px noise: well under a millimetre on the board.
  EXPECT_LT(a.pinhole_heldout_mm, 0.5);
  EXPECT_GT(a.gabp_heldout_mm, 0);
  std::cout << a.summary << "\nBP SSE start/end " << a.bp_sse_mm2.front() << " / " << a.bp_sse_mm2.back() << " mm^2, GA-BP "
            << a.gabp_sse_mm2.front() << " / " << a.gabp_sse_mm2.back() << " mm^2, GA best " << a.ga_best_sse_mm2.front()
            << " -> " << a.ga_best_sse_mm2.back() << " (" << a.ms << " ms)\n";
  o.seed = 8;
  EXPECT_NE(calib::compare_learned_mapping(kBoard, views[0], truth, o).gabp_genes, a.gabp_genes);
}

}  // namespace
}  // namespace furrow

namespace furrow {
namespace {

TEST(LearnedMapping, OpenCvLeft01AgainstTheCalibratedPinholeModel) {
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data/";
  std::vector<std::string> files;
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char name[16];
    std::snprintf(name, sizeof name, "left%02d.jpg", i);
    files.push_back(dir + name);
  }
  if (!std::filesystem::exists(files[0])) GTEST_SKIP() << "opencv-doc is not installed";
  const board::Chessboard b{9, 6, 0.025};
  const board::DetectionSet d = board::detect_chessboard_files(files, b);
  const auto views = calib::views_from_detections(d);
  const calib::MonoResult mono = calib::calibrate_mono(b, d.image_size, views);
  const calib::GaBpResult r = calib::compare_learned_mapping(b, views[0], mono.intrinsics);
  EXPECT_LT(r.pinhole_heldout_mm, 1.0);
  std::cout << "left01: " << r.summary << "; final training SSE BP " << r.bp_sse_mm2.back() << " GA-BP " << r.gabp_sse_mm2.back()
            << " mm^2\n";
}

}  // namespace
}  // namespace furrow
