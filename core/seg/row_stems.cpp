// Stem votes along blade axes and stems read along a row; see row_stems.h.
#include "core/seg/row_stems.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace furrow::seg {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

cv::Mat blade_axis_votes(const cv::Mat& plant_share, double cell_m, const StemVoteOptions& o) {
  require(!plant_share.empty() && plant_share.type() == CV_32FC1, "stem votes need a one-channel float plant share");
  require(cell_m > 0 && o.reach_m > 0, "stem votes: cell and reach must be positive");
  require(o.reach_m / cell_m <= 1000, "stem votes: reach at most 1000 cells");
  require(o.blur_cells > 0 && o.tensor_sigma_cells > 0 && o.smooth_cells > 0 && o.blur_cells <= 50 &&
              o.tensor_sigma_cells <= 50 && o.smooth_cells <= 50,
          "stem votes: blur widths must be between 0 and 50 cells");
  cv::Mat blurred, gx, gy;
  cv::GaussianBlur(plant_share, blurred, {0, 0}, o.blur_cells);
  cv::Sobel(blurred, gx, CV_32F, 1, 0, 3);
  cv::Sobel(blurred, gy, CV_32F, 0, 1, 3);
  cv::Mat jxx = gx.mul(gx), jxy = gx.mul(gy), jyy = gy.mul(gy);
  for (cv::Mat* m : {&jxx, &jxy, &jyy}) cv::GaussianBlur(*m, *m, {0, 0}, o.tensor_sigma_cells);
  const int rows = plant_share.rows, cols = plant_share.cols;
  const int reach = static_cast<int>(std::lround(o.reach_m / cell_m));
  cv::Mat votes = cv::Mat::zeros(rows, cols, CV_32F);
  for (int i = 0; i < rows; ++i) {
    const float* share = plant_share.ptr<float>(i);
    for (int j = 0; j < cols; ++j) {
      if (share[j] < 0.5f) continue;
      const double a = jxx.at<float>(i, j), b = jxy.at<float>(i, j), d = jyy.at<float>(i, j);
      const double trace = a + d;
      if (trace <= 1e-9) continue;
      const double coherence = std::sqrt((a - d) * (a - d) + 4 * b * b) / trace;
      if (coherence < o.min_coherence) continue;
      // The tensor's main direction is across the blade; its axis is at right angles to it.
      const double axis = 0.5 * std::atan2(2 * b, a - d) + 0.5 * kPi;
      const double dx = std::cos(axis), dy = std::sin(axis);
      const auto w = static_cast<float>(share[j] * coherence);
      for (int l = -reach; l <= reach; ++l) {
        const int ii = static_cast<int>(std::lround(i + l * dy)), jj = static_cast<int>(std::lround(j + l * dx));
        if (ii >= 0 && jj >= 0 && ii < rows && jj < cols) votes.at<float>(ii, jj) += w;
      }
    }
  }
  cv::GaussianBlur(votes, votes, {0, 0}, o.smooth_cells);
  double highest = 0;
  cv::minMaxLoc(votes, nullptr, &highest);
  if (highest > 0) votes *= 1.0 / highest;
  return votes;
}

std::vector<cv::Point2d> stems_along_row(const std::function<double(double, double)>& votes_at,
                                         const std::function<double(double)>& s_of_t, double t_from_m, double t_to_m,
                                         const StemPeakOptions& o) {
  require(o.band_m > 0 && o.step_m > 0 && o.along_step_m > 0 && o.separation_m > 0, "stem peaks: steps and widths must be positive");
  require(std::isfinite(t_from_m) && std::isfinite(t_to_m) && (t_to_m - t_from_m) / o.along_step_m <= 1e6 &&
              o.band_m / o.step_m <= 1e4,
          "stem peaks: the row stretch or the band is too long for its steps");
  // The strongest vote across the row at each step along it, where there is any.
  struct Sample {
    double t, s, vote;
  };
  std::vector<Sample> line;
  const auto steps_along = static_cast<int64_t>(std::floor((t_to_m - t_from_m) / o.along_step_m));
  const auto steps_across = static_cast<int64_t>(std::floor(2 * o.band_m / o.step_m));
  for (int64_t k = 0; k <= steps_along; ++k) {
    const double t = t_from_m + static_cast<double>(k) * o.along_step_m;
    Sample best{t, 0, 0};
    const double centre = s_of_t(t);
    for (int64_t q = 0; q <= steps_across; ++q) {
      const double s = centre - o.band_m + static_cast<double>(q) * o.step_m;
      const double v = votes_at(s, t);
      if (v > best.vote) best = {t, s, v};
    }
    if (best.vote > 0) line.push_back(best);
  }
  // Maxima along the row, one a plant. A maximum at the end of a stretch (the grid, the image or
  // the votes end there) may only be the foot of a slope whose top lies beyond: not taken.
  const double adjacent = 1.5 * o.along_step_m;
  std::vector<Sample> peaks;
  for (size_t q = 0; q < line.size(); ++q) {
    if (q == 0 || q + 1 == line.size() || line[q].t - line[q - 1].t > adjacent || line[q + 1].t - line[q].t > adjacent)
      continue;
    bool peak = true;
    for (size_t r = q; r-- > 0 && peak && line[q].t - line[r].t <= o.separation_m + 1e-9;)
      peak = line[r].vote < line[q].vote;  // ties go to the nearer sample
    for (size_t r = q + 1; r < line.size() && peak && line[r].t - line[q].t <= o.separation_m + 1e-9; ++r)
      peak = line[r].vote <= line[q].vote;
    if (peak) peaks.push_back(line[q]);
  }
  std::vector<cv::Point2d> out;
  if (peaks.empty()) return out;
  std::vector<double> votes;
  for (const Sample& p : peaks) votes.push_back(p.vote);
  std::nth_element(votes.begin(), votes.begin() + votes.size() / 2, votes.end());
  const double floor_vote = o.min_median_share * votes[votes.size() / 2];
  for (const Sample& p : peaks)
    if (p.vote >= floor_vote) out.emplace_back(p.t, p.s);
  return out;
}

}  // namespace furrow::seg
