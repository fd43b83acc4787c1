// `furrow match --left L --right R --detector surf|sift|orb|akaze [--ratio 0.8]
// --ransac adaptive|fixed:N|magsac --model homography|fundamental|rectified [--calib STEREO.yaml]
// [--mask M] --out MATCHES.csv`: matches with their RANSAC inlier flag (columns
// xl,yl,xr,yr,distance,inlier); the last line printed is
// `matches=N inliers=M iterations=K predicted_iterations=P ms=T`.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli/command.h"
#include "core/features/detector.h"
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
