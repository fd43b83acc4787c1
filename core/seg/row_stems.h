// Plant stems on the bird's-eye grid of the floor, for crop rows whose plants are rosettes of
// blades (maize seen from above): every blade points at its stem, so votes cast along each
// blade's axis pile up where the plant stands. The stem marks the row better than the leaf mass,
// which lies some 2.5 cm off it at random (docs/segmentation.md, crop rows); but only where the
// image resolves the blades, so detect_rows uses it near the camera and only when asked.
#pragma once
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

namespace furrow::seg {

struct StemVoteOptions {
  double blur_cells = 0.5;            // Gaussian blur of the plant share before the gradients
  double tensor_sigma_cells = 2.0;    // window of the structure tensor (a blade is 2-3 cells wide)
  double reach_m = 0.26;              // votes along the axis, either way (the longest blade, 24 cm)
  double min_coherence = 0.3;         // cells whose gradients point every way cast no vote
  double smooth_cells = 1.5;          // blur of the votes
};

// Votes of every plant cell (share >= 0.5) along its blade's axis, blurred and scaled to a
// maximum of 1. plant_share: CV_32F, 0..1, rows = distance ahead, cols = across; cell_m its side.
// Cells at the image's edge vote too, although a plant cut there ends in a straight line: leaving
// them out (a mask eroded by the tensor's window) was measured worse (docs/segmentation.md).
cv::Mat blade_axis_votes(const cv::Mat& plant_share, double cell_m, const StemVoteOptions& options);

struct StemPeakOptions {
  double band_m = 0.1;          // search across the row, either side of its current line
  double step_m = 0.005;        // sampling across the row
  double along_step_m = 0.01;   // sampling along it
  double separation_m = 0.15;   // one stem within this distance along the row (plants sown further apart)
  double min_median_share = 0.5;// a peak must reach this share of the row's median peak
};

// Stems along one row: at each step along it (t from t_from_m to t_to_m) the strongest vote
// within band_m across its line s_of_t, then the maxima along the row (none at the end of a
// stretch). votes_at(s, t) returns the vote at that floor point, 0 or less where there is none
// (outside the grid or the image). Returns (t, s).
std::vector<cv::Point2d> stems_along_row(const std::function<double(double s_m, double t_m)>& votes_at,
                                         const std::function<double(double t_m)>& s_of_t, double t_from_m, double t_to_m,
                                         const StemPeakOptions& options);

}  // namespace furrow::seg
