// The Workspace document: a folder with a JSON manifest (workspace.json) that lists the
// datasets (image sets, stereo pairs, point-cloud frames, videos, mask sets) and the results
// (calibrations, presets, evaluations) a user works on. File paths are stored relative to the
// folder so a workspace can be moved or copied as a whole.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace furrow::io {

enum class DatasetKind { ImageSet, StereoPairs, CloudFrames, Video, MaskSet };
enum class ResultKind { Calibration, StereoCalibration, LidarCalibration, Preset, Evaluation, Other };

std::string to_string(DatasetKind kind);  // "image_set", "stereo_pairs", ...
std::string to_string(ResultKind kind);   // "calibration", "stereo_calibration", ...
DatasetKind dataset_kind_from_string(const std::string& s);  // throws furrow::Error
ResultKind result_kind_from_string(const std::string& s);

struct Dataset {
  std::string name;                      // unique within the workspace; shown in the tree
  DatasetKind kind = DatasetKind::ImageSet;
  std::vector<std::string> files;        // relative to the workspace folder (absolute kept as is)
  std::vector<std::string> right_files;  // StereoPairs only: the right image of files[i]
  nlohmann::json meta = nlohmann::json::object();  // e.g. {"board": "9x6", "square_size_m": 0.025, "truth": "truth.yaml"}
};

struct ResultItem {
  std::string name;
  ResultKind kind = ResultKind::Other;
  std::string file;                      // relative to the workspace folder
  std::string created_utc;               // ISO 8601
  nlohmann::json summary = nlohmann::json::object();  // a few numbers for the tree tooltip
};

class Workspace {
 public:
  static constexpr int kFormatVersion = 1;
  static constexpr const char* kManifestName = "workspace.json";
  static constexpr const char* kAutosaveName = ".workspace.autosave.json";

  std::string title = "Untitled";
  std::vector<Dataset> datasets;
  std::vector<ResultItem> results;

  // A new, empty workspace rooted at `root` (nothing is written until save()).
  static Workspace create(const std::filesystem::path& root);
  // Reads root/workspace.json. Throws furrow::Error naming the file and what is wrong for a
  // missing, corrupt or newer-version manifest; the file on disk is never touched.
  static Workspace load(const std::filesystem::path& root);
  // Reads the autosave instead when it is newer than the manifest (after a crash).
  static Workspace load_recovering(const std::filesystem::path& root, bool* recovered = nullptr);

  // Atomic save to root/workspace.json; the previous manifest is kept as workspace.json.bak.
  void save();
  // Saves into another folder: relative file paths are rebased so they still point at the
  // same files; the workspace's root becomes `new_root`.
  void save_as(const std::filesystem::path& new_root);
  // Writes the crash-recovery copy (cheap; called periodically while dirty).
  void autosave() const;

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path manifest_path() const { return root_ / kManifestName; }
  std::filesystem::path resolve(const std::string& file) const;  // absolute path of a listed file
  std::string relative(const std::filesystem::path& file) const;  // how a path is stored

  bool dirty() const { return dirty_; }
  void mark_dirty() { dirty_ = true; }

  // Adds files (e.g. dropped on the window): images become an image set (a stereo-pair set when
  // the names pair up as left*/right*), .pcd clouds a cloud set, videos one dataset each.
  // Returns the names of the datasets created. Unknown extensions throw furrow::Error.
  std::vector<std::string> add_files(const std::vector<std::filesystem::path>& files);
  Dataset& add_dataset(Dataset dataset);   // makes the name unique ("images (2)")
  ResultItem& add_result(ResultItem item);
  void rename_dataset(size_t index, const std::string& new_name);
  void remove_dataset(size_t index);
  void rename_result(size_t index, const std::string& new_name);
  void remove_result(size_t index);
  std::optional<size_t> find_dataset(const std::string& name) const;

  nlohmann::json to_json() const;
  // Both throw furrow::Error naming root/workspace.json and the offending key for anything but a
  // well-formed manifest (wrong types, missing keys, arrays beyond the limits, a non-object root).
  static Workspace from_json(const nlohmann::json& j, const std::filesystem::path& root);
  // The manifest from its bytes (what load() does after reading the file; fuzz targets call this).
  static Workspace decode(std::string_view manifest_text, const std::filesystem::path& root);

 private:
  // `except`: the index of the item being renamed, which does not collide with itself.
  std::string unique_name(const std::string& wanted, bool dataset, std::optional<size_t> except = {}) const;
  std::filesystem::path root_;
  bool dirty_ = false;
};

// The workspace's default folder of the built-in demo: $XDG_DATA_HOME/furrow/demo or ~/.local/share/furrow/demo.
std::filesystem::path default_demo_dir();

}  // namespace furrow::io
