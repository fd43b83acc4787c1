// SURF orientation (Haar wavelets in a circle of radius 6s, sliding 60-degree window) and the
// 4x4-subregion descriptor of sums of rotated Haar responses (64 or 128 values).
#include <algorithm>
#include <cmath>

#include <opencv2/core/utility.hpp>

#include "core/features/surf.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::features {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Haar responses of side `h` (even) centred on pixel (cx, cy); false when the wavelet leaves the image.
// Both wavelets read the same 3x3 grid of integral-table corners (9 loads instead of 16).
bool haar(const IntegralImage& ii, int cx, int cy, int h, float& dx, float& dy) {
  const int r = h / 2;
  if (!ii.contains(cx - r, cy - r, h, h)) return false;
  const int64_t stride = ii.stride();
  const int64_t* t = ii.data() + static_cast<int64_t>(cy - r) * stride + (cx - r);
  const int64_t* m = t + r * stride;
  const int64_t* b = m + r * stride;
  const int64_t tl = t[0], tm = t[r], tr = t[h], ml = m[0], mr = m[h], bl = b[0], bm = b[r], br = b[h];
  // right half - left half; bottom half - top half
  dx = static_cast<float>((br - tr - bm + tm) - (bm - tm - bl + tl));
  dy = static_cast<float>((br - mr - bl + ml) - (mr - tr - ml + tl));
  return true;
}

int round_px(double v) { return static_cast<int>(std::floor(v + 0.5)); }

// Gaussian weights computed once per call: orientation (sigma 2s over the 13x13 grid in units of
// s) and descriptor (sigma 3.3s over the 20x20 sample grid).
struct Weights {
  float ori[13][13];
  float desc[20][20];
  Weights() {
    for (int j = -6; j <= 6; ++j)
      for (int i = -6; i <= 6; ++i) ori[j + 6][i + 6] = static_cast<float>(std::exp(-(i * i + j * j) / 8.0));
    for (int m = 0; m < 20; ++m)
      for (int k = 0; k < 20; ++k) {
        const double u = k - 9.5, v = m - 9.5;
        desc[m][k] = static_cast<float>(std::exp(-(u * u + v * v) / (2.0 * 3.3 * 3.3)));
      }
  }
};

// Dominant orientation in radians; false when no wavelet fits in the image.
// The weighted responses are summed into 72 bins of 5 degrees and a window of 12 bins (60
// degrees) slides round the circle in 5-degree steps, as OpenCV does; the winning window's
// summed vector gives the angle, so it is not quantised to the bins.
bool orientation(const IntegralImage& ii, const Keypoint& kp, const Weights& weights, double& angle_rad) {
  const double s = 1.2 * kp.size / 9.0;
  const int h = std::max(2, 2 * round_px(2.0 * s));
  constexpr int kBins = 72, kWindow = 12;
  double bx_sum[kBins] = {}, by_sum[kBins] = {};
  int n = 0;
  for (int j = -6; j <= 6; ++j)
    for (int i = -6; i <= 6; ++i) {
      if (i * i + j * j > 36) continue;
      float dx, dy;
      if (!haar(ii, round_px(kp.x + i * s), round_px(kp.y + j * s), h, dx, dy)) continue;
      ++n;
      if (dx == 0 && dy == 0) continue;
      const float w = weights.ori[j + 6][i + 6];
      const int bin = std::min(kBins - 1, static_cast<int>(cv::fastAtan2(dy, dx) / 5.0f));
      bx_sum[bin] += dx * w;
      by_sum[bin] += dy * w;
    }
  if (n == 0) return false;
  double sx = 0, sy = 0;
  for (int k = 0; k < kWindow; ++k) {
    sx += bx_sum[k];
    sy += by_sum[k];
  }
  double best = -1, bx = 0, by = 0;
  for (int start = 0; start < kBins; ++start) {
    const double m = sx * sx + sy * sy;
    if (m > best) {
      best = m;
      bx = sx;
      by = sy;
    }
    const int out = start, in = (start + kWindow) % kBins;
    sx += bx_sum[in] - bx_sum[out];
    sy += by_sum[in] - by_sum[out];
  }
  angle_rad = std::atan2(by, bx);
  if (angle_rad < 0) angle_rad += 2 * kPi;
  return true;
}

void describe_one(const IntegralImage& ii, const Keypoint& kp, const Weights& weights, double angle_rad, bool extended,
                  float* out) {
  const double s = 1.2 * kp.size / 9.0;
  const int h = std::max(2, 2 * round_px(s));
  const double c = std::cos(angle_rad), sn = std::sin(angle_rad);
  const int dims = extended ? 128 : 64;
  std::fill(out, out + dims, 0.0f);
  for (int m = 0; m < 20; ++m) {
    const double v = m - 9.5;
    for (int k = 0; k < 20; ++k) {
      const double u = k - 9.5;
      float dx, dy;
      if (!haar(ii, round_px(kp.x + s * (u * c - v * sn)), round_px(kp.y + s * (u * sn + v * c)), h, dx, dy)) continue;
      const float w = weights.desc[m][k];
      const float du = static_cast<float>((dx * c + dy * sn) * w), dv = static_cast<float>((-dx * sn + dy * c) * w);
      float* cell = out + ((m / 5) * 4 + k / 5) * (extended ? 8 : 4);
      if (!extended) {
        cell[0] += du;
        cell[1] += dv;
        cell[2] += std::abs(du);
        cell[3] += std::abs(dv);
      } else {
        float* a = cell + (dv >= 0 ? 0 : 2);
        a[0] += du;
        a[1] += std::abs(du);
        float* b = cell + (du >= 0 ? 4 : 6);
        b[0] += dv;
        b[1] += std::abs(dv);
      }
    }
  }
  double norm2 = 0;
  for (int i = 0; i < dims; ++i) norm2 += static_cast<double>(out[i]) * out[i];
  const float inv = norm2 > 0 ? static_cast<float>(1.0 / std::sqrt(norm2)) : 0.0f;
  for (int i = 0; i < dims; ++i) out[i] *= inv;
}

}  // namespace

cv::Mat surf_describe(const IntegralImage& ii, std::vector<Keypoint>& keypoints, const SurfOptions& o,
                      SurfReport* report) {
  const int n = static_cast<int>(keypoints.size());
  const int dims = o.extended ? 128 : 64;
  std::vector<double> angles(static_cast<size_t>(n), 0.0);
  std::vector<uint8_t> keep(static_cast<size_t>(n), 1);
  const Weights weights;
  Stopwatch clock;
  for (const Keypoint& kp : keypoints)
    require(std::isfinite(kp.x) && std::isfinite(kp.y) && std::isfinite(kp.size) && kp.size > 0,
            "SURF: a keypoint has a non-finite position or a size <= 0");
  // Orientation and descriptor in one pass (one barrier); rows of dropped keypoints are removed after.
  cv::Mat all(n, dims, CV_32F);
  auto body = [&](int a, int b) {
    for (int i = a; i < b; ++i) {
      if (!o.upright && !orientation(ii, keypoints[i], weights, angles[i])) {
        keep[i] = 0;
        continue;
      }
      describe_one(ii, keypoints[i], weights, angles[i], o.extended, all.ptr<float>(i));
    }
  };
  if (o.parallel)
    cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) { body(r.start, r.end); });
  else
    body(0, n);
  std::vector<Keypoint> kept;
  kept.reserve(keypoints.size());
  cv::Mat desc(static_cast<int>(std::count(keep.begin(), keep.end(), 1)), dims, CV_32F);
  for (int i = 0; i < n; ++i)
    if (keep[i]) {
      Keypoint kp = keypoints[i];
      kp.angle_deg = static_cast<float>(angles[i] * 180.0 / kPi);
      if (kp.angle_deg >= 360.0f) kp.angle_deg -= 360.0f;
      all.row(i).copyTo(desc.row(static_cast<int>(kept.size())));
      kept.push_back(kp);
    }
  keypoints.swap(kept);
  if (report) report->descriptor_ms = clock.elapsed_ms();
  return desc;
}

}  // namespace furrow::features
