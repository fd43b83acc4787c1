// SURF's Fast-Hessian detector: box-filter Hessian layers on the integral image, 3x3x3
// non-maximum suppression per octave, quadratic interpolation in x, y and scale.
#include <algorithm>
#include <array>
#include <string>
#include <cmath>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "core/features/surf.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::features {
namespace {

// One box of a filter as offsets of its four integral-table corners from the filter centre.
struct Box {
  int64_t o00 = 0, o01 = 0, o10 = 0, o11 = 0;
  Box() = default;
  Box(int dx0, int dy0, int w, int h, int64_t stride)
      : o00(dy0 * stride + dx0), o01(dy0 * stride + dx0 + w), o10((dy0 + h) * stride + dx0),
        o11((dy0 + h) * stride + dx0 + w) {}
  int64_t sum(const int64_t* p) const { return p[o11] - p[o10] - p[o01] + p[o00]; }
};

// A response layer: det and trace sign of one filter side, sampled every `step` pixels.
struct Layer {
  int side = 0, step = 1, cols = 0, rows = 0;
  std::vector<float> det;
  std::vector<int8_t> sign;
  // Response at image pixel (x, y); x and y must be multiples of `step`.
  float at(int x, int y) const { return det[static_cast<size_t>(y / step) * cols + x / step]; }
  int8_t sign_at(int x, int y) const { return sign[static_cast<size_t>(y / step) * cols + x / step]; }
};

// Rows per work item: all layers (and all octaves' searches) go through one cv::parallel_for_
// each, so a loaded machine pays two barriers per image rather than one per layer.
constexpr int kChunkRows = 8;

template <class Body>
void run_rows(int count, bool parallel, const Body& body) {
  if (count <= 0) return;
  if (parallel) {
    cv::parallel_for_(cv::Range(0, count), [&](const cv::Range& r) { body(r.start, r.end); });
  } else {
    body(0, count);
  }
}

void allocate_layer(const IntegralImage& ii, Layer& layer) {
  layer.cols = (ii.width() + layer.step - 1) / layer.step;
  layer.rows = (ii.height() + layer.step - 1) / layer.step;
  layer.det.assign(static_cast<size_t>(layer.cols) * layer.rows, 0.0f);
  layer.sign.assign(layer.det.size(), 0);
}

// Rows r0 <= i < r1 of an allocated layer.
void compute_layer_rows(const IntegralImage& ii, Layer& layer, int r0, int r1) {
  const int W = ii.width(), H = ii.height(), s = layer.side, st = layer.step;
  const int l = s / 3, half = s / 2;
  const int64_t stride = ii.stride();
  // Dyy: a (2l-1) x 3l box minus 3x its middle l-high lobe; Dxx is its transpose; Dxy four l x l boxes.
  const Box yy_all(-(l - 1), -half, 2 * l - 1, s, stride), yy_mid(-(l - 1), -(l / 2), 2 * l - 1, l, stride);
  const Box xx_all(-half, -(l - 1), s, 2 * l - 1, stride), xx_mid(-(l / 2), -(l - 1), l, 2 * l - 1, stride);
  const Box tl(-l, -l, l, l, stride), tr(1, -l, l, l, stride), bl(-l, 1, l, l, stride), br(1, 1, l, l, stride);
  const float inv_area = 1.0f / static_cast<float>(s * s);
  const float scale = static_cast<float>(kSurfResponseScale);
  const int x_first = (half + st - 1) / st, x_last = (W - 1 - half) / st;
  {
    for (int i = r0; i < r1; ++i) {
      const int y = i * st;
      if (y < half || y > H - 1 - half) continue;
      float* det = layer.det.data() + static_cast<size_t>(i) * layer.cols;
      int8_t* sign = layer.sign.data() + static_cast<size_t>(i) * layer.cols;
      const int64_t* row = ii.data() + static_cast<int64_t>(y) * stride;
      for (int j = x_first; j <= x_last; ++j) {
        const int64_t* p = row + static_cast<int64_t>(j) * st;
        const float dyy = static_cast<float>(yy_all.sum(p) - 3 * yy_mid.sum(p)) * inv_area;
        const float dxx = static_cast<float>(xx_all.sum(p) - 3 * xx_mid.sum(p)) * inv_area;
        const float dxy = static_cast<float>(tl.sum(p) + br.sum(p) - tr.sum(p) - bl.sum(p)) * inv_area;
        det[j] = (dxx * dyy - 0.81f * dxy * dxy) * scale;
        sign[j] = (dxx + dyy) > 0 ? 1 : -1;
      }
    }
  }
}

// Solves A x = b for a symmetric 3x3 system; false when (near) singular.
bool solve3(const double A[3][3], const double b[3], double x[3]) {
  const cv::Matx33d M(A[0][0], A[0][1], A[0][2], A[1][0], A[1][1], A[1][2], A[2][0], A[2][1], A[2][2]);
  if (std::abs(cv::determinant(M)) < 1e-12) return false;
  const cv::Vec3d r = M.solve(cv::Vec3d(b[0], b[1], b[2]), cv::DECOMP_LU);
  for (int k = 0; k < 3; ++k) x[k] = r[k];
  return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

struct RowResult {
  std::vector<Keypoint> keypoints;
  int candidates = 0, rejected_interpolation = 0, rejected_mask = 0;
};

bool keypoint_before(const Keypoint& a, const Keypoint& b) {
  if (a.response != b.response) return a.response > b.response;
  if (a.size != b.size) return a.size > b.size;
  if (a.y != b.y) return a.y < b.y;
  return a.x < b.x;
}

// The published octaves overlap (side 27 is in the first three), so one blob is often found in
// two octaves with nearly the same centre and size. The weaker copy is dropped: it is a
// duplicate, and left in it makes counts and one-to-one correspondences disagree between images
// (measured on the zoom-1.5 pair: repeatability 0.72 with the copies, 0.81 without).
// `sorted` is strongest first; a grid of 32-pixel cells finds the kept neighbours.
void drop_cross_octave_duplicates(std::vector<Keypoint>& sorted, int W, int H) {
  constexpr int kCell = 32;
  const int gw = W / kCell + 1, gh = H / kCell + 1;
  std::vector<std::vector<int>> grid(static_cast<size_t>(gw) * gh);
  std::vector<Keypoint> kept;
  kept.reserve(sorted.size());
  for (const Keypoint& k : sorted) {
    const int cx = std::clamp(static_cast<int>(k.x) / kCell, 0, gw - 1), cy = std::clamp(static_cast<int>(k.y) / kCell, 0, gh - 1);
    const int reach = static_cast<int>(std::ceil(0.3 * k.size / kCell));
    bool duplicate = false;
    for (int y = std::max(0, cy - reach); y <= std::min(gh - 1, cy + reach) && !duplicate; ++y)
      for (int x = std::max(0, cx - reach); x <= std::min(gw - 1, cx + reach) && !duplicate; ++x)
        for (const int qi : grid[static_cast<size_t>(y) * gw + x]) {
          const Keypoint& q = kept[static_cast<size_t>(qi)];
          if (q.octave != k.octave && std::abs(std::log(q.size / k.size)) < 0.4 &&
              std::hypot(q.x - k.x, q.y - k.y) < 0.2 * q.size) {
            duplicate = true;
            break;
          }
        }
    if (duplicate) continue;
    grid[static_cast<size_t>(cy) * gw + cx].push_back(static_cast<int>(kept.size()));
    kept.push_back(k);
  }
  sorted.swap(kept);
}

}  // namespace

int surf_filter_side(int octave, int layer) { return 3 * ((1 << (octave + 1)) * (layer + 1) + 1); }

std::vector<Keypoint> surf_detect(const IntegralImage& ii, const SurfOptions& o, SurfReport* report) {
  require(ii.width() > 0 && ii.height() > 0, "SURF: the image is empty");
  require(o.octaves >= 1 && o.octaves <= 8, "SURF: octaves must be 1..8");
  require(o.initial_step_px >= 1 && o.initial_step_px <= 8, "SURF: initial_step_px must be 1..8");
  require(std::isfinite(o.hessian_threshold) && o.hessian_threshold >= 0,
          "SURF: the Hessian threshold must be a finite number >= 0");
  if (!o.mask.empty())
    require(o.mask.type() == CV_8UC1 && o.mask.cols == ii.width() && o.mask.rows == ii.height(),
            "SURF: the mask must be 8-bit single-channel and the size of the image");
  SurfReport local;
  SurfReport& rep = report ? *report : local;
  Stopwatch clock;

  // Layers as published: octave o has sides surf_filter_side(o, 0..3); the first two sides of
  // each octave after the first are the second and fourth of the octave before, so they are
  // computed once at the finer step and shared.
  const int W = ii.width(), H = ii.height();
  std::vector<Layer> layers;
  std::vector<std::array<int, 4>> octave_layers;
  for (int oct = 0; oct < o.octaves; ++oct) {
    const int step = o.initial_step_px << oct;
    if (surf_filter_side(oct, 3) + 2 * step > std::min(W, H)) break;  // no full 3x3x3 neighbourhood fits
    std::array<int, 4> idx{};
    for (int l = 0; l < 4; ++l) {
      if (oct > 0 && l < 2) {
        idx[l] = octave_layers[oct - 1][l == 0 ? 1 : 3];
        continue;
      }
      Layer layer;
      layer.side = surf_filter_side(oct, l);
      layer.step = step;
      layers.push_back(std::move(layer));
      idx[l] = static_cast<int>(layers.size()) - 1;
    }
    octave_layers.push_back(idx);
  }
  // Optional side-3 layer below the first octave (its lobes are single pixels: Dyy is the
  // [1 -2 1] kernel), so that side 9 becomes a middle layer and blobs down to sigma ~1.6 px are
  // found; the published layout starts detecting at side 15 (sigma ~2.7 px).
  int fine_layer = -1;
  if (o.finest_layer && !octave_layers.empty()) {
    Layer layer;
    layer.side = 3;
    layer.step = o.initial_step_px;
    layers.push_back(std::move(layer));
    fine_layer = static_cast<int>(layers.size()) - 1;
  }
  require(!octave_layers.empty(), "SURF: the image (" + std::to_string(W) + "x" + std::to_string(H) +
                                      ") is smaller than the first octave needs (" +
                                      std::to_string(surf_filter_side(0, 3) + 2 * o.initial_step_px) + " pixels each way)");
  std::vector<std::array<int, 2>> layer_items;  // layer, first row
  for (size_t li = 0; li < layers.size(); ++li) {
    allocate_layer(ii, layers[li]);
    for (int r = 0; r < layers[li].rows; r += kChunkRows) layer_items.push_back({static_cast<int>(li), r});
  }
  run_rows(static_cast<int>(layer_items.size()), o.parallel, [&](int a, int b) {
    for (int k = a; k < b; ++k) {
      Layer& layer = layers[static_cast<size_t>(layer_items[k][0])];
      compute_layer_rows(ii, layer, layer_items[k][1], std::min(layer.rows, layer_items[k][1] + kChunkRows));
    }
  });
  rep.hessian_ms = clock.elapsed_ms();
  clock.restart();

  const float threshold = static_cast<float>(o.hessian_threshold);
  std::vector<Keypoint> all;
  struct OctaveSearch {
    int st = 0, rows = 0;
    std::vector<int> stack_idx;
    std::vector<RowResult> per_row;
  };
  std::vector<OctaveSearch> searches(octave_layers.size());
  std::vector<std::array<int, 2>> row_items;  // octave, first row
  for (size_t oct = 0; oct < octave_layers.size(); ++oct) {
    OctaveSearch& se = searches[oct];
    se.st = o.initial_step_px << oct;
    se.rows = (H + se.st - 1) / se.st;
    se.per_row.resize(static_cast<size_t>(se.rows));
    se.stack_idx.assign(octave_layers[oct].begin(), octave_layers[oct].end());
    if (oct == 0 && fine_layer >= 0) se.stack_idx.insert(se.stack_idx.begin(), fine_layer);
    for (int r = 0; r < se.rows; r += kChunkRows) row_items.push_back({static_cast<int>(oct), r});
  }
  run_rows(static_cast<int>(row_items.size()), o.parallel, [&](int item_a, int item_b) {
  for (int item = item_a; item < item_b; ++item) {
    const size_t oct = static_cast<size_t>(row_items[item][0]);
    OctaveSearch& se = searches[oct];
    const int st = se.st;
    const std::vector<int>& stack_idx = se.stack_idx;
    std::vector<RowResult>& per_row = se.per_row;
    const int r0 = row_items[item][1], r1 = std::min(se.rows, r0 + kChunkRows);
    for (size_t m = 1; m + 1 < stack_idx.size(); ++m) {
      const Layer& below = layers[stack_idx[m - 1]];
      const Layer& mid = layers[stack_idx[m]];
      const Layer& above = layers[stack_idx[m + 1]];
      const int margin = above.side / 2 + st;  // the layer above needs its whole filter at +-1 cell
      const Layer* stack[3] = {&below, &mid, &above};
      // Each layer is read through row pointers: octave cell (i, j) is layer cell (i r, j r)
      // with r = st / layer step (1 or 2 for a layer shared with the octave below).
      const int ratio[3] = {st / below.step, st / mid.step, st / above.step};
      {
        for (int i = r0; i < r1; ++i) {
          const int y = i * st;
          if (y < margin || y > H - 1 - margin) continue;
          RowResult& out = per_row[static_cast<size_t>(i)];
          const float* rowp[3][3];
          for (int ls = 0; ls < 3; ++ls)
            for (int dy = -1; dy <= 1; ++dy)
              rowp[ls][dy + 1] = stack[ls]->det.data() + static_cast<size_t>((i + dy) * ratio[ls]) * stack[ls]->cols;
          const float* mid_row = rowp[1][1];
          for (int j = (margin + st - 1) / st; j * st <= W - 1 - margin; ++j) {
            const int x = j * st;
            const float v = mid_row[j * ratio[1]];
            if (v <= threshold) continue;
            bool is_max = true;
            float n[3][3][3];
            for (int ls = 0; ls < 3 && is_max; ++ls)
              for (int dy = 0; dy < 3 && is_max; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                  const float w = rowp[ls][dy][(j + dx) * ratio[ls]];
                  n[ls][dy][dx + 1] = w;
                  // Ties go to the first in scan order, so a two-sample plateau (a blob
                  // centred between samples) still yields one maximum.
                  const bool after = ls > 1 || (ls == 1 && (dy > 1 || (dy == 1 && dx > 0)));
                  if ((ls != 1 || dx != 0 || dy != 1) && (after ? w > v : w >= v)) {
                    is_max = false;
                    break;
                  }
                }
            if (!is_max) continue;
            ++out.candidates;
            // Quadratic fit (Brown & Lowe 2002): one Newton step from central differences,
            // in units of cells (x, y) and layers (s).
            const double g[3] = {-(n[1][1][2] - n[1][1][0]) / 2.0, -(n[1][2][1] - n[1][0][1]) / 2.0,
                                 -(n[2][1][1] - n[0][1][1]) / 2.0};
            const double dxx = n[1][1][2] - 2.0 * v + n[1][1][0];
            const double dyy = n[1][2][1] - 2.0 * v + n[1][0][1];
            const double dss = n[2][1][1] - 2.0 * v + n[0][1][1];
            const double dxy = (n[1][2][2] - n[1][2][0] - n[1][0][2] + n[1][0][0]) / 4.0;
            const double dxs = (n[2][1][2] - n[2][1][0] - n[0][1][2] + n[0][1][0]) / 4.0;
            const double dys = (n[2][2][1] - n[2][0][1] - n[0][2][1] + n[0][0][1]) / 4.0;
            const double A[3][3] = {{dxx, dxy, dxs}, {dxy, dyy, dys}, {dxs, dys, dss}};
            double off[3];
            if (!solve3(A, g, off) || std::abs(off[0]) >= 1 || std::abs(off[1]) >= 1 || std::abs(off[2]) >= 1) {
              ++out.rejected_interpolation;
              continue;
            }
            Keypoint kp;
            kp.x = static_cast<float>(x + off[0] * st);
            kp.y = static_cast<float>(y + off[1] * st);
            kp.size = static_cast<float>(mid.side + off[2] * (above.side - mid.side));
            kp.response = v;
            kp.laplacian = mid.sign_at(x, y);
            kp.octave = static_cast<int>(oct);
            if (!o.mask.empty()) {
              const int mx = std::clamp(static_cast<int>(std::lround(kp.x)), 0, W - 1);
              const int my = std::clamp(static_cast<int>(std::lround(kp.y)), 0, H - 1);
              if (o.mask.at<uint8_t>(my, mx) == 0) {
                ++out.rejected_mask;
                continue;
              }
            }
            out.keypoints.push_back(kp);
          }
        }
      }
    }
  }
  });
  for (OctaveSearch& se : searches)
    for (RowResult& r : se.per_row) {
      rep.candidates += r.candidates;
      rep.rejected_interpolation += r.rejected_interpolation;
      rep.rejected_mask += r.rejected_mask;
      all.insert(all.end(), r.keypoints.begin(), r.keypoints.end());
    }
  std::sort(all.begin(), all.end(), keypoint_before);
  drop_cross_octave_duplicates(all, W, H);
  if (o.max_features > 0 && all.size() > static_cast<size_t>(o.max_features))
    all.resize(static_cast<size_t>(o.max_features));
  rep.extrema_ms = clock.elapsed_ms();
  return all;
}

FeatureSet surf_detect_and_describe(const cv::Mat& image, const SurfOptions& options, SurfReport* report) {
  require(!image.empty(), "SURF: the image is empty");
  require(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3 || image.channels() == 4),
          "SURF: expected an 8-bit grey, BGR or BGRA image");
  SurfReport local;
  SurfReport& rep = report ? *report : local;
  Stopwatch clock;
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  else
    gray = image;
  const IntegralImage ii(gray);
  rep.integral_ms = clock.elapsed_ms();
  FeatureSet set;
  set.keypoints = surf_detect(ii, options, &rep);
  set.detect_ms = clock.elapsed_ms();
  clock.restart();
  set.descriptors = surf_describe(ii, set.keypoints, options, &rep);
  set.describe_ms = clock.elapsed_ms();
  set.norm = cv::NORM_L2;
  return set;
}

}  // namespace furrow::features
