// `furrow match --left L --right R --detector surf|sift|orb|akaze [--ratio 0.8]
// --ransac adaptive|fixed:N|magsac --model homography|fundamental|rectified [--calib STEREO.yaml]
// [--mask M] --out MATCHES.csv`: matches with their RANSAC inlier flag (columns
// xl,yl,xr,yr,distance,inlier); the last line printed is
// `matches=N inliers=M iterations=K predicted_iterations=P ms=T`.
// With --depth-csv F (needs --calib; images already rectified) each match's disparity, depth and
// 3-D point in the rectified left camera frame go to F; with --truth-disparity GT.png the
// inliers' disparity error against it (and with --calib the depth error) is printed.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "app/cli/command.h"
#include "core/dataset/formats.h"
#include <opencv2/imgcodecs.hpp>

#include "core/features/detector.h"
#include "core/features/stereo_positioning.h"
#include "core/features/image_input.h"
#include "core/features/matcher.h"
#include "core/features/ransac.h"
#include "core/io/atomic_file.h"
#include "core/io/calibration_file.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::app {
namespace {

struct MatchArgs {
  std::string left, right, detector = "surf", ransac = "adaptive", model = "homography", calib, mask, out;
  std::string matcher = "bf";
  std::string depth_csv, truth_disparity;
  double truth_scale = 1.0;
  double ratio = 0.8, threshold = NAN, ransac_threshold_px = 2.0, confidence = 0.99;
  double row_tolerance_px = 2.0, min_depth_m = 1.0;
  int max_features = 0;
  bool cross_check = false, no_gating = false;
  uint64_t seed = 1;
};

void parse_ransac(const std::string& spec, features::RansacOptions& o) {
  if (spec == "adaptive") {
    o.mode = features::RansacMode::Adaptive;
  } else if (spec == "magsac") {
    o.mode = features::RansacMode::Magsac;
  } else if (spec.rfind("fixed:", 0) == 0) {
    o.mode = features::RansacMode::Fixed;
    int n = 0;
    try {
      size_t used = 0;
      n = std::stoi(spec.substr(6), &used);
      require(used == spec.size() - 6, "");
    } catch (const std::exception&) {
      throw Error("--ransac " + spec + ": expected fixed:N with N a whole number of iterations, e.g. fixed:500");
    }
    require(n >= 1, "--ransac fixed:N needs N >= 1");
    o.fixed_iterations = n;
  } else {
    throw Error("--ransac " + spec + ": use adaptive, fixed:N or magsac");
  }
}

}  // namespace

void add_match_command(CLI::App& root, CommandContext& context) {
  auto* cmd = root.add_subcommand("match", "Match keypoints between two images and separate inliers with RANSAC");
  auto a = std::make_shared<MatchArgs>();
  cmd->add_option("--left", a->left, "Left (first) image")->required();
  cmd->add_option("--right", a->right, "Right (second) image")->required();
  cmd->add_option("--detector", a->detector, "surf | sift | orb | akaze")->default_val("surf");
  cmd->add_option("--max", a->max_features, "Strongest N keypoints per image (0: all)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--threshold", a->threshold, "Detector threshold (see furrow features --help)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--matcher", a->matcher, "bf | flann")->default_val("bf");
  cmd->add_option("--ratio", a->ratio, "Lowe ratio test (>= 1: off)")->default_val(0.8)->check(CLI::PositiveNumber);
  cmd->add_flag("--cross-check", a->cross_check, "Keep mutual best matches only");
  cmd->add_flag("--no-laplacian-gating", a->no_gating, "SURF: also compare blobs of opposite polarity");
  cmd->add_option("--ransac", a->ransac, "adaptive | fixed:N | magsac")->default_val("adaptive");
  cmd->add_option("--model", a->model, "homography | fundamental | rectified (images already rectified)")
      ->default_val("homography");
  cmd->add_option("--ransac-threshold", a->ransac_threshold_px, "Inlier threshold, pixels (transfer or Sampson error)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--confidence", a->confidence, "p of k = log(1-p)/log(1-w^n)")->check(CLI::Range(0.5, 0.999999));
  cmd->add_option("--row-tolerance", a->row_tolerance_px, "Rectified: |y_l - y_r| bound, pixels")->check(CLI::PositiveNumber);
  cmd->add_option("--min-depth-m", a->min_depth_m, "Rectified with --calib: nearest depth, sets disparity <= f b / Z_min")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--calib", a->calib, "Stereo calibration (any format furrow export writes) for the rectified model");
  cmd->add_option("--mask", a->mask, "Mask image (size of both images): detect only where nonzero");
  cmd->add_option("--seed", a->seed, "RANSAC sampler seed");
  cmd->add_option("--out", a->out, "Output CSV: xl,yl,xr,yr,distance,inlier")->required();
  cmd->add_option("--depth-csv", a->depth_csv,
                  "With --calib (rectified images): per-match CSV xl,yl,xr,yr,disparity_px,depth_m,x_m,y_m,z_m,inlier");
  cmd->add_option("--truth-disparity", a->truth_disparity,
                  "Ground-truth disparity image of the left view (8/16-bit PNG, 0 = unknown; Middlebury style): "
                  "prints the inliers' disparity error");
  cmd->add_option("--truth-scale", a->truth_scale, "Truth pixel value per pixel of disparity (Middlebury full size: 1)")
      ->check(CLI::PositiveNumber);
  cmd->callback([&context, a] {
    Stopwatch total;
    features::RansacOptions ro;
    parse_ransac(a->ransac, ro);
    ro.model = features::ransac_model_from_name(a->model);
    ro.threshold_px = a->ransac_threshold_px;
    ro.confidence = a->confidence;
    ro.row_tolerance_px = a->row_tolerance_px;
    ro.seed = a->seed;
    if (!a->calib.empty()) {
      const io::CalibrationRecord rec = io::read_calibration(a->calib);
      require(rec.stereo, "--calib " + a->calib + " is a mono calibration; the rectified model needs a stereo one");
      const double f = rec.rectification.P1(0, 0);
      const double b = cv::norm(rec.T);
      require(f > 0 && b > 0, "--calib " + a->calib + " has no rectified focal length (P1) or baseline (T)");
      ro.max_disparity_px = f * b / a->min_depth_m;
      std::cout << cv::format("rectified: f=%.2f px baseline=%.4f m Z_min=%.2f m -> disparity <= %.1f px\n", f, b,
                              a->min_depth_m, ro.max_disparity_px);
    } else if (ro.model == features::RansacModel::Rectified) {
      std::cout << "rectified: no --calib, so only 0 < disparity is enforced (no Z_min bound)\n";
    }

    features::DetectorOptions d;
    d.kind = features::detector_from_name(a->detector);
    d.max_features = a->max_features;
    d.threshold = a->threshold;
    const cv::Mat left = features::read_gray_image(a->left), right = features::read_gray_image(a->right);
    features::DetectorOptions dl = d, dr = d;
    if (!a->mask.empty()) {
      dl.mask = features::read_mask(a->mask, left.size());
      dr.mask = features::read_mask(a->mask, right.size());
    }
    const features::FeatureSet fl = features::detect_features(left, dl), fr = features::detect_features(right, dr);
    features::MatchOptions mo;
    mo.matcher = features::matcher_from_name(a->matcher);
    mo.ratio = a->ratio;
    mo.cross_check = a->cross_check;
    mo.laplacian_gating = !a->no_gating;
    const features::MatchResult m = features::match_features(fl, fr, mo);
    std::vector<cv::Point2d> pl, pr;
    for (const features::Match& x : m.matches) {
      pl.push_back({fl.keypoints[x.left].x, fl.keypoints[x.left].y});
      pr.push_back({fr.keypoints[x.right].x, fr.keypoints[x.right].y});
    }
    const features::RansacReport r = features::ransac(pl, pr, ro);
    require(r.success, cv::format("RANSAC found no %s model: %zu matches (%zu and %zu keypoints); a %s needs at least %d. "
                                  "Try a lower --threshold, a looser --ratio or another --detector",
                                  a->model.c_str(), m.matches.size(), fl.keypoints.size(), fr.keypoints.size(),
                                  a->model.c_str(), r.sample_size));
    std::ostringstream csv;
    csv << "xl,yl,xr,yr,distance,inlier\n";
    for (size_t i = 0; i < m.matches.size(); ++i)
      csv << cv::format("%.3f,%.3f,%.3f,%.3f,%.5g,%d\n", pl[i].x, pl[i].y, pr[i].x, pr[i].y, m.matches[i].distance,
                        static_cast<int>(r.inliers[i]));
    io::write_file_atomic(a->out, csv.str());
    // Depth per match: d = (x_l - x_r) - (cx_l - cx_r), Z = f b / d, in the rectified left frame.
    std::optional<features::RectifiedGeometry> geometry;
    if (!a->calib.empty()) geometry = features::rectified_geometry(io::read_calibration(a->calib).rectification);
    require(a->depth_csv.empty() || geometry, "--depth-csv needs --calib STEREO.yaml (the focal length and baseline)");
    auto disparity_of = [&](size_t i) {
      return (pl[i].x - pr[i].x) - (geometry ? geometry->cx_left_px - geometry->cx_right_px : 0.0);
    };
    if (!a->depth_csv.empty()) {
      const features::RectifiedGeometry& g = *geometry;
      std::ostringstream dc;
      dc << "xl,yl,xr,yr,disparity_px,depth_m,x_m,y_m,z_m,inlier\n";
      for (size_t i = 0; i < m.matches.size(); ++i) {
        const double d = disparity_of(i);
        if (d > 0) {
          const double z = g.focal_px * g.baseline_m / d;
          dc << cv::format("%.3f,%.3f,%.3f,%.3f,%.4f,%.5f,%.5f,%.5f,%.5f,%d\n", pl[i].x, pl[i].y, pr[i].x, pr[i].y, d, z,
                           (pl[i].x - g.cx_left_px) * z / g.focal_px, (pl[i].y - g.cy_px) * z / g.focal_px, z,
                           static_cast<int>(r.inliers[i]));
        } else {  // no finite depth: empty depth columns, not a made-up number
          dc << cv::format("%.3f,%.3f,%.3f,%.3f,%.4f,,,,,%d\n", pl[i].x, pl[i].y, pr[i].x, pr[i].y, d,
                           static_cast<int>(r.inliers[i]));
        }
      }
      io::write_file_atomic(a->depth_csv, dc.str());
      std::cout << "wrote " << a->depth_csv << "\n";
    }
    if (!a->truth_disparity.empty()) {
      const cv::Mat gt = dataset::read_image_unchanged(a->truth_disparity, "ground-truth disparity");
      require(gt.type() == CV_8UC1 || gt.type() == CV_16UC1,
              "--truth-disparity " + a->truth_disparity + ": expected an 8- or 16-bit single-channel disparity image");
      require(gt.size() == left.size(), "--truth-disparity " + a->truth_disparity + ": its size differs from the left image's");
      std::vector<double> disp_err, depth_err;
      for (size_t i = 0; i < m.matches.size(); ++i) {
        if (!r.inliers[i]) continue;
        const int x = static_cast<int>(std::lround(pl[i].x)), y = static_cast<int>(std::lround(pl[i].y));
        if (x < 0 || y < 0 || x >= gt.cols || y >= gt.rows) continue;
        const double raw = gt.type() == CV_8UC1 ? gt.at<uint8_t>(y, x) : gt.at<uint16_t>(y, x);
        if (raw == 0) continue;  // unknown in the truth
        const double d_true = raw / a->truth_scale, d = disparity_of(i);
        disp_err.push_back(d - d_true);
        if (geometry && d > 0) {
          const double fb = geometry->focal_px * geometry->baseline_m;
          depth_err.push_back(fb / d - fb / d_true);
        }
      }
      require(!disp_err.empty(), "--truth-disparity " + a->truth_disparity + ": no inlier lands on a known truth pixel");
      const features::ErrorCdf c = features::error_cdf(disp_err);
      std::cout << cv::format("truth: compared=%zu disparity_error_median_px=%.3f p90_px=%.3f within_1px=%.4f", c.sorted.size(),
                              c.median, c.p90, c.fraction_within(1.0));
      if (!depth_err.empty()) std::cout << cv::format(" depth_error_median_m=%.4f", features::error_cdf(depth_err).median);
      std::cout << "\n";
    }
    std::cout << cv::format("keypoints left=%zu right=%zu detect_ms=%.2f+%.2f match_ms=%.2f ransac_ms=%.2f\n",
                            fl.keypoints.size(), fr.keypoints.size(), fl.detect_ms + fl.describe_ms,
                            fr.detect_ms + fr.describe_ms, m.ms, r.ms);
    std::cout << "wrote " << a->out << "\n";
    std::cout << cv::format("matches=%zu inliers=%d iterations=%d predicted_iterations=%lld ms=%.2f\n", m.matches.size(),
                            r.inlier_count, r.iterations, r.predicted_iterations, total.elapsed_ms());
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
