// The rig simulator's rendered captures (core/synth) through detection and the mono solver:
// the calibration comes back to the simulated truth, and the bad captures get their reasons.
#include <gtest/gtest.h>

#include "core/board/detect.h"
#include "core/calib/mono.h"
#include "core/synth/capture_set.h"

namespace furrow {
namespace {

TEST(SimulatedCalibration, RenderedMonoSetRecoversTruthAndExplainsBadCaptures) {
  synth::MonoSetOptions o;
  o.seed = 3;
  o.plan.views = 20;
  o.plan.motion_blur_views = 1;
  o.plan.partly_outside_views = 1;
  o.plan.no_board_views = 1;
  const board::Chessboard b{o.board.cols, o.board.rows, o.board.square_size_m};
  std::vector<calib::View> views, exact_views;
  std::vector<board::ImageDetection> bad;
  std::vector<synth::CaptureKind> bad_kinds;
  cv::Point2d bias(0, 0);
  double max_good_edge = 0;
  int biased = 0;
  synth::generate_mono_views(o, {}, [&](synth::SimulatedView&& v) {
    board::ImageDetection d = board::detect_chessboard(v.shots[0].image, b);
    d.source = v.shots[0].file;
    if (v.kind == synth::CaptureKind::Good) {
      max_good_edge = std::max(max_good_edge, d.edge_width_px);
      EXPECT_TRUE(d.found()) << d.source << ": " << d.reason;
      if (d.found()) {  // detection bias against the renderer's exact corners (either numbering)
        const auto& truth = v.shots[0].corners;
        cv::Point2d fwd(0, 0), rev(0, 0);
        double efwd = 0, erev = 0;
        for (size_t k = 0; k < truth.size(); ++k) {
          const cv::Point2d a = cv::Point2d(d.corners[k]) - truth[k], b = cv::Point2d(d.corners[k]) - truth[truth.size() - 1 - k];
          fwd += a, rev += b, efwd += a.dot(a), erev += b.dot(b);
        }
        bias += (efwd < erev ? fwd : rev) * (1.0 / truth.size());
        calib::View exact{d.source, {}};
        for (const cv::Point2d& p : truth) exact.image_points.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
        exact_views.push_back(exact);
        ++biased;
      }
      if (d.found()) views.push_back({d.source, d.corners});
    } else {
      bad.push_back(d);
      bad_kinds.push_back(v.kind);
    }
  });
  ASSERT_GE(views.size(), 18u);
  std::cout << "mean corner offset from the renderer's truth: (" << bias.x / biased << ", " << bias.y / biased << ") px\n";
  const calib::MonoResult r = calib::calibrate_mono(b, {o.camera.width, o.camera.height}, views);
  const camera::Intrinsics& t = o.camera;
  // The renderer's exact corners must give back its truth: checks simulator and solver agree.
  const calib::MonoResult exact = calib::calibrate_mono(b, {o.camera.width, o.camera.height}, exact_views);
  std::cout << "from exact corners: fx " << exact.intrinsics.fx << " cx " << exact.intrinsics.cx << " cy " << exact.intrinsics.cy
            << " rms " << exact.pixel_rms << "\n";
  EXPECT_NEAR(exact.intrinsics.cy, t.cy, 0.05);
  std::cout << "simulated: fx " << r.intrinsics.fx << " +- " << r.intrinsics_sigma.fx << " (truth " << t.fx << "), cx "
            << r.intrinsics.cx << " +- " << r.intrinsics_sigma.cx << " (truth " << t.cx << "), cy " << r.intrinsics.cy << " +- "
            << r.intrinsics_sigma.cy << " (truth " << t.cy << "), rms " << r.pixel_rms << " px\n";
  EXPECT_NEAR(r.intrinsics.fx, t.fx, 1e-3 * t.fx);
  EXPECT_NEAR(r.intrinsics.fy, t.fy, 1e-3 * t.fy);
  EXPECT_NEAR(r.intrinsics.cx, t.cx, 0.5);
  EXPECT_NEAR(r.intrinsics.cy, t.cy, 0.5);
  ASSERT_EQ(bad.size(), 3u);
  for (size_t i = 0; i < bad.size(); ++i) {
    std::cout << synth::to_string(bad_kinds[i]) << " -> " << board::to_string(bad[i].status) << ": " << bad[i].reason
              << " (edge width " << bad[i].edge_width_px << " px, good views up to " << max_good_edge << ")\n";
    EXPECT_FALSE(bad[i].found()) << synth::to_string(bad_kinds[i]);
    EXPECT_FALSE(bad[i].reason.empty());
  }
  EXPECT_EQ(bad[0].status, board::DetectionStatus::TooBlurred);
  EXPECT_EQ(bad[1].status, board::DetectionStatus::PartlyOutside);
  EXPECT_EQ(bad[2].status, board::DetectionStatus::NotFound);
}

}  // namespace
}  // namespace furrow
