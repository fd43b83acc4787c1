// Features panel: SURF/SIFT/ORB/AKAZE matching between the two images of a stereo pair, shown
// side by side with match lines (inliers green, outliers red), filters on descriptor distance,
// response and scale, detector and RANSAC settings applied live (recomputed in a background job,
// never in the draw loop), a clicked match's two patches zoomed with its distance, per-stage
// timings, the RANSAC best-inlier-count vs iteration plot with the eq. 22 prediction, and the
// depth CDF when a stereo calibration is in the workspace: against truth where the dataset has a
// truth depth per pair (the demo's "simulated stereo field", opened first because its meta names
// its calibration) and on the built-in synthetic field scene, whose depth is known exactly.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/shell/icons.h"
#include "app/shell/panel.h"
#include "core/features/stereo_positioning.h"

namespace furrow::widgets {
class ImageView;
}

namespace furrow::app {

class FeaturesPanel : public Panel {
 public:
  FeaturesPanel();
  ~FeaturesPanel() override;
  std::string name() const override { return "Features"; }
  const char* icon() const override { return ICON_EXCHANGE; }
  bool can_open(const io::Workspace& workspace, const io::Dataset& d) const override;
  void open_dataset(AppContext& context, size_t dataset_index) override;
  void step(AppContext& context, int delta) override;
  void draw(AppContext& context) override;

  // What the last job computed (UI thread).
  struct Computed {
    cv::Mat composite;                      // left | right, BGR, rectified when a calibration applies
    int left_width = 0;
    features::StereoMatchResult result;     // matches with inlier flags of the chosen model
    bool metric = false;                    // depth in metres is meaningful (calibration or synthetic)
    std::string model;                      // the RANSAC model used ("auto" resolved)
    std::string geometry_source;            // "synthetic field", "calibration <name>", "none"
    std::vector<double> depth_errors_pct;   // synthetic: 100 |Z - Z_true| / Z_true of inliers
    std::vector<double> depths_m;           // inlier depths
    double total_ms = 0;
  };
  const Computed* computed() const { return computed_.get(); }
  bool busy() const { return job_ >= 0; }
  int drawn_inlier_lines() const { return drawn_inliers_; }
  int drawn_outlier_lines() const { return drawn_outliers_; }
  int selected_match() const { return selected_; }
  const widgets::ImageView& pair_view() const { return *view_; }
  void use_synthetic_scene(AppContext& context);

 private:
  struct MatchSettings {
    int detector = 0;           // surf, sift, orb, akaze
    double threshold = NAN;     // detector units; NaN = default
    int max_features = 1500;
    int mode = 0;               // adaptive, fixed, magsac
    int model = 0;              // auto, homography, fundamental, rectified
    double threshold_px = 2.0;  // rectified: row tolerance; others: transfer / Sampson
    double confidence = 0.99;
    int fixed_iterations = 1000;
    double ratio = 0.8;
  };
  struct Filters {
    double max_distance = 1e9;
    double min_response = 0;
    double min_size_px = 0, max_size_px = 1e9;
    bool inliers_only = false;
  };
  void start_job(AppContext& context);
  void rebuild_overlay();
  void select_near(const cv::Point2d& composite_pt);
  bool passes(const features::StereoMatch& m) const;
  void draw_controls(AppContext& context);
  void draw_details(float width);

  int generation_ = -1;
  std::optional<size_t> dataset_;
  bool synthetic_ = false;
  size_t current_ = 0;
  MatchSettings settings_;
  Filters filters_;
  bool dirty_ = true;       // settings changed since the last job started
  int job_ = -1;
  std::string error_;
  std::shared_ptr<const Computed> computed_;
  std::shared_ptr<int> alive_ = std::make_shared<int>(0);
  int selected_ = -1;
  int drawn_inliers_ = 0, drawn_outliers_ = 0;
  std::unique_ptr<widgets::ImageView> view_, patch_left_, patch_right_;
};

}  // namespace furrow::app
