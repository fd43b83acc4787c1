// `furrow segment eval|tune`: segmentation metrics against ground-truth masks and the factor
// auto-tune (core/seg). Masks are matched to images by file stem.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "app/cli/command.h"
#include "app/cli/seg_cli_common.h"
#include "core/dataset/image_sets.h"
#include "core/io/atomic_file.h"
#include "core/seg/metrics.h"
#include "core/seg/preset_io.h"
#include "core/seg/tune.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::app {
namespace {

namespace fs = std::filesystem;

struct LabelledSet {
  std::vector<fs::path> image_paths;
  std::vector<cv::Mat> images;
  std::vector<cv::Mat> masks;  // class masks, 255 = class
};

// Every image of `images_dir` with its mask of `masks_dir`, matched by stem (core/dataset).
LabelledSet load_labelled(const std::string& images_dir, const std::string& masks_dir, int positive) {
  dataset::MaskSetOptions o;
  o.positive = positive;
  dataset::ImageMaskSet capture = dataset::ImageMaskSet::from_folders(images_dir, masks_dir, o);
  LabelledSet set;
  for (std::int64_t i = 0; i < *capture.size(); ++i) {
    dataset::Frame f = capture.read(i);
    set.image_paths.push_back(f.source);
    set.images.push_back(std::move(f.image));
    set.masks.push_back(std::move(f.truth));
  }
  return set;
}

std::string metric_line(const seg::Metrics& m) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(4) << "PA=" << m.pa << " CPA=" << m.cpa << " MPA=" << m.mpa << " IoU=" << m.iou
    << " MIoU=" << m.miou;
  return s.str();
}

struct EvalArgs {
  SegArgs seg;
  std::string images, masks, csv, save_masks;
  int positive = 255;
  bool reference = false;
};

void add_eval(CLI::App& group, CommandContext& context) {
  auto* cmd = group.add_subcommand("eval", "Segment images and score them against ground-truth masks (PA CPA MPA IoU MIoU)");
  auto a = std::make_shared<EvalArgs>();
  add_seg_options(*cmd, a->seg);
  cmd->add_option("--images", a->images, "Folder of images")->required();
  cmd->add_option("--masks", a->masks, "Folder of ground-truth masks, matched by file stem")->required();
  cmd->add_option("--positive", a->positive, "Mask value of the class: 255 or 0")->check(CLI::IsMember({0, 255}));
  cmd->add_option("--csv", a->csv, "Write per-image rows to this CSV file");
  cmd->add_option("--save-masks", a->save_masks, "Write each predicted mask (255 = class) into this folder");
  cmd->add_flag("--reference", a->reference, "Use the straightforward OpenCV float pipeline instead of the fast path");
  cmd->callback([&context, a] {
    const seg::SegmentOptions options = make_segment_options(a->seg);
    const LabelledSet set = load_labelled(a->images, a->masks, a->positive);
    require(!set.images.empty(), "no images found in " + a->images);
    std::ostringstream csv;
    csv << "image,PA,CPA,MPA,IoU,MIoU,threshold,ms\n";
    seg::Confusion total;
    double ms = 0;
    std::cout << "factor " << seg::factor_to_string(options.factor) << ", range " << seg::to_string(options.range)
              << ", threshold " << seg::to_string(options.threshold) << ", " << set.images.size() << " images\n";
    std::cout << std::left << std::setw(24) << "image" << std::right << std::setw(9) << "PA" << std::setw(9) << "CPA"
              << std::setw(9) << "MPA" << std::setw(9) << "IoU" << std::setw(9) << "MIoU" << std::setw(6) << "T"
              << std::setw(9) << "ms" << "\n";
    for (size_t i = 0; i < set.images.size(); ++i) {
      Stopwatch watch;
      const seg::SegmentResult r =
          a->reference ? seg::segment_reference(set.images[i], options) : seg::segment_fast(set.images[i], options);
      const double t = watch.elapsed_ms();
      ms += t;
      if (!a->save_masks.empty()) {
        fs::create_directories(a->save_masks);
        std::vector<uchar> png;
        cv::imencode(".png", r.mask, png);
        io::write_file_atomic(fs::path(a->save_masks) / (set.image_paths[i].stem().string() + ".png"),
                              std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
      }
      const seg::Confusion c = seg::confusion(r.mask, set.masks[i]);
      total += c;
      const seg::Metrics m = seg::metrics_from(c);
      const std::string name = set.image_paths[i].filename().string();
      std::cout << std::left << std::setw(24) << name << std::right << std::fixed << std::setprecision(4) << std::setw(9)
                << m.pa << std::setw(9) << m.cpa << std::setw(9) << m.mpa << std::setw(9) << m.iou << std::setw(9)
                << m.miou << std::setw(6) << r.threshold << std::setw(9) << std::setprecision(2) << t << "\n";
      csv << name << std::fixed << std::setprecision(6) << "," << m.pa << "," << m.cpa << "," << m.mpa << "," << m.iou
          << "," << m.miou << "," << r.threshold << "," << std::setprecision(3) << t << "\n";
    }
    if (!a->csv.empty()) io::write_file_atomic(a->csv, csv.str());
    std::cout << metric_line(seg::metrics_from(total)) << std::fixed << std::setprecision(3)
              << " ms_per_image=" << ms / static_cast<double>(set.images.size()) << "\n";
    context.exit_code = 0;
  });
}

struct TuneArgs {
  std::string images, masks, save_preset;
  int positive = 255;
};

void add_tune(CLI::App& group, CommandContext& context) {
  auto* cmd = group.add_subcommand("tune", "Find the colour factor that best separates the masks' class (Fisher), beside every preset");
  auto a = std::make_shared<TuneArgs>();
  cmd->add_option("--images", a->images, "Folder of images")->required();
  cmd->add_option("--masks", a->masks, "Folder of ground-truth masks, matched by file stem")->required();
  cmd->add_option("--positive", a->positive, "Mask value of the class: 255 or 0")->check(CLI::IsMember({0, 255}));
  cmd->add_option("--save-preset", a->save_preset, "Write the best factor as a preset YAML for the robot");
  cmd->callback([&context, a] {
    const LabelledSet set = load_labelled(a->images, a->masks, a->positive);
    require(!set.images.empty(), "no images found in " + a->images);
    const seg::TuneResult r = seg::tune_factor(set.images, set.masks, seg::TuneOptions{});
    std::cout << std::fixed << std::setprecision(4) << "fisher direction (R, G, B) = (" << r.fisher_r << ", " << r.fisher_g
              << ", " << r.fisher_b << ") over " << r.images << " images\n";
    std::cout << std::left << std::setw(22) << "factor" << std::right << std::setw(9) << "IoU" << std::setw(9) << "PA"
              << std::setw(9) << "CPA" << std::setw(9) << "MPA" << std::setw(9) << "MIoU" << "\n";
    auto row = [](const seg::FactorScore& s, const std::string& tag) {
      std::cout << std::left << std::setw(22) << (s.spec + tag) << std::right << std::fixed << std::setprecision(4)
                << std::setw(9) << s.metrics.iou << std::setw(9) << s.metrics.pa << std::setw(9) << s.metrics.cpa
                << std::setw(9) << s.metrics.mpa << std::setw(9) << s.metrics.miou << "\n";
    };
    for (const seg::FactorScore& p : r.presets) row(p, "");
    row(r.tuned, " (tuned)");
    if (!a->save_preset.empty()) {
      seg::SegmentOptions o;
      o.factor = r.best.factor;
      seg::save_preset(a->save_preset, o);
      std::cout << "saved preset " << a->save_preset << "\n";
    }
    std::cout << "best=" << factor_spec(r.best.factor) << " IoU=" << std::fixed << std::setprecision(4)
              << r.best.metrics.iou << "\n";
    context.exit_code = 0;
  });
}

}  // namespace

void add_segment_command(CLI::App& root, CommandContext& context) {
  CLI::App& group = subcommand_group(root, "segment", "Colour-index segmentation: evaluate against masks, auto-tune the factor");
  add_eval(group, context);
  add_tune(group, context);
}

}  // namespace furrow::app
