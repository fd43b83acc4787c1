// The per-frame analysis behind the live sliders.
#include "core/seg/live.h"

#include "core/util/timing.h"

namespace furrow::seg {

FrameAnalysis analyze_frame(const cv::Mat& bgr, const FrameAnalysisOptions& options, const cv::Mat& truth_class_mask) {
  Stopwatch total;
  FrameAnalysis out;
  SegmentOptions seg = options.segment;
  seg.want_index_image = true;  // the panel shows the grey index beside the mask
  out.segmentation = segment_fast(bgr, seg);
  out.timings = out.segmentation.timings;
  for (NavMethod m : options.methods) {
    Stopwatch watch;
    NavOptions nav = options.nav;
    nav.method = m;
    out.lines.push_back(fit_navigation_line(out.segmentation.mask, nav));
    if (options.camera) {
      const NavLineResult& line = out.lines.back();
      if (line.found) {
        out.ground.push_back(line_to_ground(line.line, *options.camera, bgr.rows));
      } else {
        GroundLine g;
        g.reason = line.reason;
        out.ground.push_back(g);
      }
    }
    out.timings.push_back({"line: " + to_string(m), watch.elapsed_ms()});
  }
  if (!truth_class_mask.empty()) {
    Stopwatch watch;
    out.metrics = metrics_from(confusion(out.segmentation.mask, truth_class_mask));
    out.timings.push_back({"metrics", watch.elapsed_ms()});
  }
  out.total_ms = total.elapsed_ms();
  return out;
}

}  // namespace furrow::seg
