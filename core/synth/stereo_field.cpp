// Textured stereo field scene with exact disparity (see stereo_field.h).
#include "core/synth/stereo_field.h"

#include <cmath>
#include <limits>
#include <random>

#include <opencv2/imgproc.hpp>

#include "core/features/synthetic_texture.h"
#include "core/util/error.h"

namespace furrow::synth {

namespace {

// Crop rows as brightness bands in world X (lateral), so both views agree on where a row is.
double row_gain(double X_m, const StereoFieldOptions& o) {
  const double u = (X_m - o.row_offset_m) / o.row_spacing_m;
  const double frac = std::abs(u - std::round(u)) * o.row_spacing_m;  // metres to the nearest row centre
  return frac <= 0.5 * o.row_width_m ? 1.25 : 0.7;
}

// Shifts each row of `src` left by disparity(y): out(x, y) = src(x + d(y), y), linear interpolation.
cv::Mat shift_rows(const cv::Mat& src, const cv::Mat& disparity_px) {
  cv::Mat map_x(src.size(), CV_32F), map_y(src.size(), CV_32F);
  for (int y = 0; y < src.rows; ++y)
    for (int x = 0; x < src.cols; ++x) {
      map_x.at<float>(y, x) = float(x) + disparity_px.at<float>(y, x);
      map_y.at<float>(y, x) = float(y);
    }
  cv::Mat out;
  cv::remap(src, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

}  // namespace

StereoField make_stereo_field(const StereoFieldOptions& o) {
  if (o.size.width < 32 || o.size.height < 32) throw Error("stereo field: image size must be at least 32x32 pixels");
  if (!(o.focal_px > 0) || !(o.baseline_m > 0) || !(o.camera_height_m > 0))
    throw Error("stereo field: focal_px, baseline_m and camera_height_m must be positive");
  if (!(o.horizon_row_px >= 0 && o.horizon_row_px < o.size.height - 1))
    throw Error("stereo field: horizon_row_px must lie inside the image");
  if (!(o.row_spacing_m > 0) || !(o.row_width_m > 0)) throw Error("stereo field: row spacing and width must be positive");
  const cv::Rect image_rect(0, 0, o.size.width, o.size.height);
  if (o.obstacle) {
    if ((o.obstacle_box & image_rect) != o.obstacle_box || o.obstacle_box.area() == 0)
      throw Error("stereo field: obstacle_box must be a non-empty rectangle inside the image");
    if (!(o.obstacle_depth_m > 0)) throw Error("stereo field: obstacle_depth_m must be positive");
    const double bottom = o.obstacle_box.y + o.obstacle_box.height - 1;
    if (bottom > o.horizon_row_px && o.focal_px * o.camera_height_m / (bottom - o.horizon_row_px) < o.obstacle_depth_m)
      throw Error("stereo field: the obstacle must be nearer than the ground behind its bottom row");
  }

  StereoField f;
  f.focal_px = o.focal_px;
  f.baseline_m = o.baseline_m;
  f.principal_px = {0.5 * (o.size.width - 1), o.horizon_row_px};
  const double cx = f.principal_px.x, cy = f.principal_px.y;

  // Ground (and backdrop) in the left view: texture times the row pattern.
  cv::Mat texture = features::make_textured_image(o.size, o.seed);
  cv::Mat ground(o.size, CV_32F), ground_disp(o.size, CV_32F), depth(o.size, CV_32F);
  for (int y = 0; y < o.size.height; ++y) {
    const double dy = y - cy;
    const double Z = dy > 0.5 ? o.focal_px * o.camera_height_m / dy : std::numeric_limits<double>::infinity();
    for (int x = 0; x < o.size.width; ++x) {
      const double t = texture.at<uint8_t>(y, x);
      const double gain = std::isfinite(Z) ? row_gain((x - cx) * Z / o.focal_px, o) : 0.9;
      ground.at<float>(y, x) = float(t * gain);
      ground_disp.at<float>(y, x) = std::isfinite(Z) ? float(o.baseline_m * dy / o.camera_height_m) : 0.f;
      depth.at<float>(y, x) = float(Z);
    }
  }
  cv::Mat right = shift_rows(ground, ground_disp);
  cv::Mat left = ground.clone();
  cv::Mat disparity = ground_disp.clone();
  f.obstacle_mask = cv::Mat::zeros(o.size, CV_8U);

  if (o.obstacle) {
    const double d = o.focal_px * o.baseline_m / o.obstacle_depth_m;
    cv::Mat board;
    features::make_textured_image(o.size, o.seed + 7919).convertTo(board, CV_32F);
    const cv::Rect& b = o.obstacle_box;
    board(b).copyTo(left(b));
    disparity(b).setTo(float(d));
    depth(b).setTo(float(o.obstacle_depth_m));
    f.obstacle_mask(b).setTo(255);
    // Right view: the board's pixels land at x - d; the rest stays the ground.
    cv::Mat board_disp(o.size, CV_32F, cv::Scalar(float(d)));
    cv::Mat board_right = shift_rows(board, board_disp);
    for (int y = b.y; y < b.y + b.height; ++y)
      for (int x = 0; x < o.size.width; ++x) {
        const double xl = x + d;
        if (xl >= b.x && xl <= b.x + b.width - 1) right.at<float>(y, x) = board_right.at<float>(y, x);
      }
    const double ucx = b.x + 0.5 * (b.width - 1), ucy = b.y + 0.5 * (b.height - 1);
    f.obstacle_centre_m = {(ucx - cx) * o.obstacle_depth_m / o.focal_px, (ucy - cy) * o.obstacle_depth_m / o.focal_px,
                           o.obstacle_depth_m};
  }

  std::mt19937_64 rng(o.seed * 2654435761ull + 17);
  std::normal_distribution<float> noise(0.f, float(o.noise_sigma));
  for (cv::Mat* m : {&left, &right})
    if (o.noise_sigma > 0)
      for (int y = 0; y < m->rows; ++y)
        for (int x = 0; x < m->cols; ++x) m->at<float>(y, x) += noise(rng);
  left.convertTo(f.left, CV_8U);   // saturating
  right.convertTo(f.right, CV_8U);
  f.disparity_px = disparity;
  f.depth_m = depth;
  return f;
}

}  // namespace furrow::synth
