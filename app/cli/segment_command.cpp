// `furrow segment eval|tune`: segmentation metrics against ground-truth masks and the
// cross-validated recipe auto-tune (core/seg/cross_validation.h). Masks are matched to images by file stem.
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
#include "core/seg/cross_validation.h"
#include "core/seg/metrics.h"
#include "core/seg/preset_io.h"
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
  int folds = 5;
  int group_chars = 0;
  int max_weight = 8;
  bool factor_only = false;
  bool augment_light = false;
  bool no_flatten_light = false;
  bool no_smooth = false;
};

void add_tune(CLI::App& group, CommandContext& context) {
  auto* cmd = group.add_subcommand(
      "tune", "Cross-validated recipe tuning by image: factor families, range, threshold and morphology, in-sample and held-out IoU");
  auto a = std::make_shared<TuneArgs>();
  cmd->add_option("--images", a->images, "Folder of images")->required();
  cmd->add_option("--masks", a->masks, "Folder of ground-truth masks, matched by file stem")->required();
  cmd->add_option("--positive", a->positive, "Mask value of the class: 255 or 0")->check(CLI::IsMember({0, 255}));
  cmd->add_option("--folds", a->folds, "Cross-validation folds by image (0 or >= images: leave one image out; default 5)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--group-chars", a->group_chars,
                  "Keep images whose file stems share the first N characters in one fold (a session, a light)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-weight", a->max_weight, "Bound on |weight| of fitted integer factors (default 8)")
      ->check(CLI::Range(1, 42));
  cmd->add_flag("--augment-light", a->augment_light,
                "Also score every image at exposure x0.6, x1.5, warm and cold white balance and in shadow (kept in its fold)");
  cmd->add_flag("--no-flatten-light", a->no_flatten_light,
                "Do not try light-flattened frames (--flatten-light) as candidates: raw frames only");
  cmd->add_flag("--no-smooth", a->no_smooth, "Do not try smoothing the frame before the index (--smooth) as a candidate");
  cmd->add_flag("--factor-only", a->factor_only, "Tune the factor only (min-max + Otsu, no morphology)");
  cmd->add_option("--save-preset", a->save_preset, "Write the best recipe as a preset YAML for the robot");
  cmd->callback([&context, a] {
    const LabelledSet set = load_labelled(a->images, a->masks, a->positive);
    require(!set.images.empty(), "no images found in " + a->images);
    seg::RecipeTuneOptions options;
    options.folds = a->folds;
    options.fit.max_integer_weight = a->max_weight;
    options.tune_recipe = !a->factor_only;
    options.augment_light = a->augment_light;
    if (a->no_flatten_light) options.flatten_light_width_fractions.clear();
    if (a->no_smooth) options.smooth_sigmas_px.clear();
    if (a->group_chars > 0) {
      std::map<std::string, int> ids;
      for (const fs::path& p : set.image_paths) {
        const std::string key = p.stem().string().substr(0, static_cast<size_t>(a->group_chars));
        options.groups.push_back(ids.emplace(key, static_cast<int>(ids.size())).first->second);
      }
    }
    const seg::RecipeTuneResult r = seg::tune_recipe(set.images, set.masks, options);
    std::cout << r.images << " images, " << r.folds << (options.groups.empty() ? " folds by image" : " folds by group")
              << (r.folds == r.images ? " (leave one image out)" : "") << "; IoU_in: fitted and scored on all images, "
              << "IoU_held: each fold scored by a fit without it\n";
    std::cout << std::left << std::setw(17) << "stage" << std::setw(64) << "factor | range | threshold | morphology [| flat S] [| smooth S]"
              << std::right << std::setw(9) << "IoU_in" << std::setw(10) << "IoU_held" << std::setw(9) << "PA_held" << "\n";
    for (const seg::CandidateScore& c : r.candidates) {
      std::string label = c.label;
      if (c.chromatic_input) label += " (*)";
      std::cout << std::left << std::setw(17) << c.stage << std::setw(64) << label << std::right << std::fixed
                << std::setprecision(4) << std::setw(9) << c.in_sample.iou << std::setw(10) << c.held_out.iou
                << std::setw(9) << c.held_out.pa << "\n";
    }
    std::cout << "(*) chromatic input r,g,b = R/(R+G+B): reported, not selectable (--factor cannot express it); "
                 "flat S: on light-flattened frames (--flatten-light S); smooth S: the frame blurred first (--smooth S)\n";
    std::cout << "why: " << r.why << "\n";
    const seg::SegmentOptions& best = r.best.recipe;
    std::cout << "recipe: --factor " << factor_spec(best.factor) << " --range " << seg::to_string(best.range)
              << " --threshold " << seg::to_string(best.threshold) << " --morphology " << seg::to_string(best.morphology);
    if (best.morphology != seg::Morphology::None) std::cout << " --morph-kernel " << best.morph_kernel_px;
    if (best.flatten_light_sigma_px > 0) std::cout << " --flatten-light " << std::defaultfloat << best.flatten_light_sigma_px;
    if (best.smooth_sigma_px > 0) std::cout << " --smooth " << std::defaultfloat << best.smooth_sigma_px;
    std::cout << std::fixed << std::setprecision(4) << "  (in-sample IoU " << r.best.in_sample.iou << ")\n";
    if (!a->save_preset.empty()) {
      seg::save_preset(a->save_preset, best);
      std::cout << "saved preset " << a->save_preset << "\n";
    }
    std::cout << "best=" << factor_spec(best.factor) << " IoU=" << std::fixed << std::setprecision(4) << r.best.held_out.iou
              << "\n";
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
