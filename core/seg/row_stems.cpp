// Stem votes along blade axes and stems read along a row; see row_stems.h.
#include "core/seg/row_stems.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace furrow::seg {

cv::Mat blade_axis_votes(const cv::Mat& plant_share, double cell_m, const StemVoteOptions& o) {
  require(!plant_share.empty() && plant_share.type() == CV_32FC1, "stem votes need a one-channel float plant share");
  require(cell_m > 0 && o.reach_m > 0 && o.reach_m / cell_m <= 1000, "stem votes: cell and reach must be positive");
  require(o.blur_cells > 0 && o.tensor_sigma_cells > 0 && o.smooth_cells > 0, "stem votes: blur widths must be positive");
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
      const double axis = 0.5 * std::atan2(2 * b, a - d) + 0.5 * 3.14159265358979323846;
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
  // The strongest vote across the row at each step along it.
  struct Sample {
    double t, s, vote;
  };
  std::vector<Sample> line;
  for (double t = t_from_m; t <= t_to_m; t += o.along_step_m) {
    Sample best{t, 0, -1};
    const double centre = s_of_t(t);
    for (double ds = -o.band_m; ds <= o.band_m + 1e-12; ds += o.step_m) {
      const double v = votes_at(centre + ds, t);
      if (v > best.vote) best = {t, centre + ds, v};
    }
    if (best.vote >= 0) line.push_back(best);
  }
  // Maxima along the row: one a plant.
  std::vector<Sample> peaks;
  for (size_t q = 0; q < line.size(); ++q) {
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
