#include "core/dataset/workspace_capture.h"

#include <map>
#include <system_error>

#include "core/dataset/cloud_captures.h"
#include "core/dataset/formats.h"
#include "core/dataset/image_sets.h"
#include "core/dataset/streams.h"
#include "core/util/error.h"

namespace furrow::dataset {

namespace fs = std::filesystem;

namespace {

fs::path meta_path(const io::Workspace& w, const io::Dataset& d, const char* key) {
  if (!d.meta.is_object() || !d.meta.contains(key) || !d.meta[key].is_string()) return {};
  return w.resolve(d.meta[key].get<std::string>());
}

fs::path sibling_dir(const io::Workspace& w, const io::Dataset& d, const char* name) {
  if (d.files.empty()) return {};
  const fs::path parent = w.resolve(d.files.front()).parent_path();
  const fs::path candidate = parent.parent_path() / name;
  std::error_code ec;
  if (candidate != parent && fs::is_directory(candidate, ec)) return candidate;
  return {};
}

// A mask set's images: meta "images" or an "images" folder beside the masks.
fs::path images_dir_of_mask_set(const io::Workspace& w, const io::Dataset& d) {
  fs::path images = meta_path(w, d, "images");
  std::error_code ec;
  if (images.empty() || !fs::is_directory(images, ec)) images = sibling_dir(w, d, "images");
  return images;
}

}  // namespace

fs::path find_masks_dir(const io::Workspace& workspace, const io::Dataset& dataset) {
  if (dataset.kind == io::DatasetKind::MaskSet)
    return dataset.files.empty() ? fs::path() : workspace.resolve(dataset.files.front()).parent_path();
  std::error_code ec;
  if (fs::path p = meta_path(workspace, dataset, "masks"); !p.empty() && fs::is_directory(p, ec)) return p;
  return sibling_dir(workspace, dataset, "masks");
}

bool is_segmentation_dataset(const io::Workspace& workspace, const io::Dataset& dataset) {
  switch (dataset.kind) {
    case io::DatasetKind::Video: return !dataset.files.empty();
    case io::DatasetKind::ImageSet: return !dataset.files.empty() && !find_masks_dir(workspace, dataset).empty();
    case io::DatasetKind::MaskSet: return !dataset.files.empty() && !images_dir_of_mask_set(workspace, dataset).empty();
    default: return false;
  }
}

CaptureSpec camera_spec(int index) {
  CaptureSpec s;
  s.kind = CaptureSpec::Kind::Camera;
  s.camera_index = index;
  s.where = Camera::device_path(index);
  return s;
}

CaptureSpec capture_spec(const io::Workspace& workspace, const io::Dataset& d) {
  CaptureSpec s;
  s.where = "dataset '" + d.name + "'";
  s.truth = meta_path(workspace, d, "truth");
  if (s.truth.empty() && !d.files.empty()) {
    // farm-scene layout: DIR/images/NNN.png beside DIR/truth.yaml
    const fs::path guess = workspace.resolve(d.files.front()).parent_path().parent_path() / "truth.yaml";
    std::error_code ec;
    if (fs::is_regular_file(guess, ec)) s.truth = guess;
  }
  if (d.meta.is_object() && d.meta.contains("factor") && d.meta["factor"].is_string()) s.factor = d.meta["factor"].get<std::string>();
  if (d.meta.is_object() && d.meta.contains("positive") && d.meta["positive"].is_number_integer())
    s.mask_positive = d.meta["positive"].get<int>() == 0 ? 0 : 255;
  switch (d.kind) {
    case io::DatasetKind::Video:
      s.kind = CaptureSpec::Kind::Video;
      if (!d.files.empty()) s.video = workspace.resolve(d.files.front());
      return s;
    case io::DatasetKind::CloudFrames:
      s.kind = CaptureSpec::Kind::CloudFrames;
      for (const std::string& f : d.files) s.clouds.push_back(workspace.resolve(f));
      return s;
    case io::DatasetKind::StereoPairs:
      s.kind = CaptureSpec::Kind::StereoPairs;
      for (const std::string& f : d.files) s.images.push_back(workspace.resolve(f));
      for (const std::string& f : d.right_files) s.right.push_back(workspace.resolve(f));
      return s;
    case io::DatasetKind::MaskSet: {
      s.kind = CaptureSpec::Kind::Images;
      std::map<std::string, fs::path> images;
      std::error_code ec;
      const fs::path dir = images_dir_of_mask_set(workspace, d);
      if (!dir.empty())
        for (const auto& e : fs::directory_iterator(dir, ec))
          if (e.is_regular_file(ec) && is_image_file(e.path())) images[e.path().stem().string()] = e.path();
      for (const std::string& f : d.files) {
        const fs::path m = workspace.resolve(f);
        auto it = images.find(m.stem().string());
        if (it == images.end()) continue;
        s.images.push_back(it->second);
        s.masks.push_back(m);
        ++s.masks_found;
      }
      return s;
    }
    case io::DatasetKind::ImageSet: {
      s.kind = CaptureSpec::Kind::Images;
      for (const std::string& f : d.files) s.images.push_back(workspace.resolve(f));
      if (const fs::path masks_dir = find_masks_dir(workspace, d); !masks_dir.empty()) {
        s.masks = match_masks_by_stem(s.images, masks_dir);
        for (const fs::path& m : s.masks) s.masks_found += m.empty() ? 0 : 1;
        return s;
      }
      if (const fs::path clouds_dir = meta_path(workspace, d, "clouds"); !clouds_dir.empty()) {
        // Camera-LiDAR captures: one scan per image, matched by stem (a missing one keeps the
        // expected name, and ImageCloudPairs names it when it is read).
        s.kind = CaptureSpec::Kind::ImageCloudPairs;
        std::map<std::string, fs::path> by_stem;
        std::error_code ec;
        if (fs::is_directory(clouds_dir, ec))
          for (const auto& e : fs::directory_iterator(clouds_dir, ec))
            if (e.is_regular_file(ec) && is_cloud_file(e.path())) by_stem[e.path().stem().string()] = e.path();
        for (const fs::path& image : s.images) {
          auto it = by_stem.find(image.stem().string());
          s.clouds.push_back(it == by_stem.end() ? clouds_dir / (image.stem().string() + ".pcd") : it->second);
        }
      }
      return s;
    }
  }
  return s;
}

std::unique_ptr<Capture> open_capture(const CaptureSpec& s) {
  switch (s.kind) {
    case CaptureSpec::Kind::None: throw Error("no capture chosen: pick a dataset");
    case CaptureSpec::Kind::Images: {
      if (s.masks.empty()) return std::make_unique<ImageSet>(s.images, s.where);
      MaskSetOptions o;
      o.positive = s.mask_positive;
      o.require_masks = false;
      return std::make_unique<ImageMaskSet>(s.images, s.masks, s.where, o);
    }
    case CaptureSpec::Kind::StereoPairs: return std::make_unique<StereoPairs>(s.images, s.right, s.where);
    case CaptureSpec::Kind::Video:
      require(!s.video.empty(), "no video file in " + s.where);
      return std::make_unique<VideoFile>(s.video);
    case CaptureSpec::Kind::Camera: return std::make_unique<Camera>(s.camera_index);
    case CaptureSpec::Kind::CloudFrames: return std::make_unique<CloudFrames>(s.clouds, s.where);
    case CaptureSpec::Kind::ImageCloudPairs: return std::make_unique<ImageCloudPairs>(s.images, s.clouds, s.where);
  }
  throw Error("unknown capture kind");
}

}  // namespace furrow::dataset
