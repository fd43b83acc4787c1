// Stem votes and stems along a row, on drawn rosettes and drawn vote profiles with known stems.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/seg/row_stems.h"
#include "core/util/error.h"

namespace furrow::seg {
namespace {

// A rosette on a 1 cm grid: `blades` tapering blades 12-20 cm long from the stem at (cx, cy)
// cells, at angles that leave the leaf mass off the stem (all on one side when lopsided).
void draw_rosette(cv::Mat& share, double cx, double cy, int blades, bool lopsided, double phase) {
  for (int b = 0; b < blades; ++b) {
    const double a = lopsided ? phase + 1.2 * b / blades : phase + 6.2831853 * b / blades;
    const double len = 12 + 8 * std::fmod(0.37 * b + 0.2, 1.0);
    for (double u = 0; u <= len; u += 0.25) {
      const double half = 1.3 * std::sin(3.14159265 * std::pow(u / len, 0.7));
      for (double v = -half; v <= half; v += 0.25) {
        const int x = static_cast<int>(std::lround(cx + u * std::cos(a) - v * std::sin(a)));
        const int y = static_cast<int>(std::lround(cy + u * std::sin(a) + v * std::cos(a)));
        if (x >= 0 && y >= 0 && x < share.cols && y < share.rows) share.at<float>(y, x) = 1.0f;
      }
    }
  }
}

cv::Point strongest(const cv::Mat& votes) {
  cv::Point at;
  cv::minMaxLoc(votes, nullptr, nullptr, nullptr, &at);
  return at;
}

}  // namespace

TEST(RowStems, VotesPeakAtTheStemNotAtTheLeafMass) {
  // Four blades fanned over 70 degrees: the leaf mass lies some 8 cm from the stem.
  cv::Mat share = cv::Mat::zeros(80, 80, CV_32F);
  draw_rosette(share, 40, 40, 4, true, 0.3);
  const cv::Moments m = cv::moments(share);
  const cv::Point2d mass(m.m10 / m.m00, m.m01 / m.m00);
  ASSERT_GT(std::hypot(mass.x - 40, mass.y - 40), 5.0);  // the leaf mass would mislead
  const cv::Mat votes = blade_axis_votes(share, 0.01, StemVoteOptions{});
  const cv::Point at = strongest(votes);
  EXPECT_LE(std::hypot(at.x - 40, at.y - 40), 2.0) << "peak at " << at;
  EXPECT_FLOAT_EQ(static_cast<float>(cv::norm(votes, cv::NORM_INF)), 1.0f);
}

TEST(RowStems, EachOfTwoPlantsGetsItsOwnPeak) {
  cv::Mat share = cv::Mat::zeros(60, 120, CV_32F);
  draw_rosette(share, 30, 30, 6, false, 0.2);
  draw_rosette(share, 85, 32, 5, false, 1.1);
  const cv::Mat votes = blade_axis_votes(share, 0.01, StemVoteOptions{});
  for (const cv::Point2d stem : {cv::Point2d(30, 30), cv::Point2d(85, 32)}) {
    const cv::Rect around(static_cast<int>(stem.x) - 12, static_cast<int>(stem.y) - 12, 25, 25);
    cv::Point at = strongest(votes(around));
    at += around.tl();
    EXPECT_LE(std::hypot(at.x - stem.x, at.y - stem.y), 2.0) << "peak at " << at << " for the stem at " << stem;
  }
}

TEST(RowStems, RefusesWhatItCannotUse) {
  EXPECT_THROW(blade_axis_votes(cv::Mat(), 0.01, {}), Error);
  EXPECT_THROW(blade_axis_votes(cv::Mat::zeros(4, 4, CV_8U), 0.01, {}), Error);
  EXPECT_THROW(blade_axis_votes(cv::Mat::zeros(4, 4, CV_32F), 0, {}), Error);
  StemVoteOptions far;
  far.reach_m = 1e6;  // a million cells along every axis: refused, not looped over
  EXPECT_THROW(blade_axis_votes(cv::Mat::zeros(4, 4, CV_32F), 0.01, far), Error);
  const auto none = [](double, double) { return -1.0; };
  const auto line = [](double) { return 0.0; };
  EXPECT_THROW(stems_along_row(none, line, 0, 1e9, {}), Error);
  EXPECT_TRUE(stems_along_row(none, line, 0, 5, {}).empty());
  // Votes of 0 everywhere: no stem, not one at the edge of the band (it would pull the row aside).
  EXPECT_TRUE(stems_along_row([](double, double) { return 0.0; }, line, 0, 5, {}).empty());
  // Nothing but plain leaves: no vote pile, no stem anywhere.
  EXPECT_EQ(cv::countNonZero(blade_axis_votes(cv::Mat::zeros(20, 20, CV_32F), 0.01, {})), 0);
}

TEST(RowStems, StemsAlongARowOnePerPlant) {
  // Stems every 25 cm along a row that drifts 1 cm per metre, each off it by a known few mm, as
  // vote bumps 1.5 cm wide. Weaker bumps must not count: blade crossings between two plants (a
  // fifth as strong, 12.5 cm from each) and a lone one where plant 8 is missing (0.3).
  std::vector<cv::Point2d> truth;  // (t, s)
  for (int k = 0; k < 16; ++k)
    if (k != 8) truth.emplace_back(1.0 + 0.25 * k, 0.01 * (1.0 + 0.25 * k) + 0.004 * std::sin(1.7 * k));
  const auto row = [](double t) { return 0.01 * t; };
  const auto bump = [](double s, double t, double at_s, double at_t) {
    return std::exp(-0.5 * ((t - at_t) * (t - at_t) + (s - at_s) * (s - at_s)) / (0.015 * 0.015));
  };
  const auto votes = [&](double s, double t) {
    if (t < 0.9 || t > 5.0) return -1.0;
    double v = 0.3 * bump(s, t, row(3.0) + 0.03, 3.0);  // the missing plant's slot
    for (const cv::Point2d& p : truth) {
      v = std::max(v, bump(s, t, p.y, p.x));
      v = std::max(v, 0.2 * bump(s, t, row(p.x + 0.125) + 0.05, p.x + 0.125));
    }
    return v;
  };
  const std::vector<cv::Point2d> found = stems_along_row(votes, row, 0.5, 5.5, StemPeakOptions{});
  ASSERT_EQ(found.size(), truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(found[i].x, truth[i].x, 0.006);
    EXPECT_NEAR(found[i].y, truth[i].y, 0.003);
  }
}

}  // namespace furrow::seg
