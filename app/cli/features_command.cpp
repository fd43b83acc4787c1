// `furrow features --image IMG --detector surf|sift|orb|akaze [--max N] [--threshold T] [--mask M]
// --out KP.csv`: keypoints of one image, CSV header x,y,size,angle,response,laplacian.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli/command.h"
#include "core/features/detector.h"
#include "core/features/image_input.h"
#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace furrow::app {
namespace {

struct FeaturesArgs {
  std::string image, detector = "surf", mask, out;
  int max_features = 0;
  double threshold = NAN;
  bool extended = false, upright = false;
};

}  // namespace

void add_features_command(CLI::App& root, CommandContext& context) {
  auto* cmd = root.add_subcommand("features", "Detect and describe keypoints (SURF, SIFT, ORB, AKAZE) and write them as CSV");
  auto a = std::make_shared<FeaturesArgs>();
  cmd->add_option("--image", a->image, "Image file")->required();
  cmd->add_option("--detector", a->detector, "surf | sift | orb | akaze")->default_val("surf");
  cmd->add_option("--max", a->max_features, "Keep the strongest N keypoints (0: all)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--threshold", a->threshold,
                  "Detector threshold: SURF Hessian (OpenCV units, 400), SIFT contrast (0.04), ORB FAST (20), AKAZE (0.001)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--mask", a->mask, "Mask image of the same size: detect only where nonzero");
  cmd->add_flag("--extended", a->extended, "SURF: 128-value descriptors");
  cmd->add_flag("--upright", a->upright, "SURF: U-SURF, no orientation");
  cmd->add_option("--out", a->out, "Output CSV: x,y,size,angle,response,laplacian")->required();
  cmd->callback([&context, a] {
    features::DetectorOptions o;
    o.kind = features::detector_from_name(a->detector);
    o.max_features = a->max_features;
    o.threshold = a->threshold;
    o.surf.extended = a->extended;
    o.surf.upright = a->upright;
    const cv::Mat image = features::read_gray_image(a->image);
    if (!a->mask.empty()) o.mask = features::read_mask(a->mask, image.size());
    const features::FeatureSet f = features::detect_features(image, o);
    std::ostringstream csv;
    csv << "x,y,size,angle,response,laplacian\n";
    for (const features::Keypoint& k : f.keypoints)
      csv << cv::format("%.3f,%.3f,%.3f,%.3f,%.6g,%d\n", k.x, k.y, k.size, k.angle_deg, k.response, k.laplacian);
    io::write_file_atomic(a->out, csv.str());
    std::cout << cv::format("keypoints=%zu detector=%s detect_ms=%.2f describe_ms=%.2f\n", f.keypoints.size(),
                            features::to_string(o.kind).c_str(), f.detect_ms, f.describe_ms);
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
