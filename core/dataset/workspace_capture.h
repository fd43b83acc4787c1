// How a workspace dataset becomes a capture: its files resolved to absolute paths, the masks
// matched by stem (a "masks" folder beside the images or meta "masks"), the synth truth file,
// then the reader of core/dataset that fits. The panels, the CLI and the tests open datasets here.
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/dataset/capture.h"
#include "core/io/workspace.h"

namespace furrow::dataset {

// What a dataset holds, resolved. Plain data: copied to reader threads and jobs.
struct CaptureSpec {
  enum class Kind { None, Images, StereoPairs, Video, Camera, CloudFrames, ImageCloudPairs } kind = Kind::None;
  std::vector<std::filesystem::path> images;  // Images: the frames in order; StereoPairs: the left images
  std::vector<std::filesystem::path> right;   // StereoPairs: right[i] pairs with images[i]
  std::vector<std::filesystem::path> masks;   // Images: ground truth per frame (empty path = none); empty = no masks
  std::vector<std::filesystem::path> clouds;  // CloudFrames; ImageCloudPairs: clouds[i] was taken with images[i]
  std::filesystem::path video;                // Video: the file
  int camera_index = 0;                       // Camera: /dev/video<index>
  std::filesystem::path truth;                // synth truth.yaml (camera model, true poses); may be empty
  std::string factor;                         // dataset's suggested colour factor SPEC (meta "factor"); may be empty
  int mask_positive = 255;                    // mask value of the class (meta "positive": 255 or 0)
  size_t masks_found = 0;                     // how many frames have a ground-truth mask
  std::string where;                          // the dataset's name or folder, for messages
};

// The masks folder of a dataset: meta "masks" (relative to the workspace) or a "masks" folder
// beside the images' folder (images/NNN.png <-> masks/NNN.png). Empty when there is none.
std::filesystem::path find_masks_dir(const io::Workspace& workspace, const io::Dataset& dataset);
// True for image sets and mask sets that come with masks, and for videos.
bool is_segmentation_dataset(const io::Workspace& workspace, const io::Dataset& dataset);
// Resolves the dataset's files, masks (matched by stem) and truth file. An image set without
// masks whose meta names a "clouds" folder becomes image + cloud pairs (matched by stem). Never throws for a
// dataset whose files are missing: opening the capture says what is wrong.
CaptureSpec capture_spec(const io::Workspace& workspace, const io::Dataset& dataset);
// A live camera as a spec.
CaptureSpec camera_spec(int index);

// The reader for `spec` (opening a video or camera takes a moment). Images with masks become an
// ImageMaskSet whose frames carry truth when their mask exists. Throws furrow::Error.
std::unique_ptr<Capture> open_capture(const CaptureSpec& spec);

}  // namespace furrow::dataset
