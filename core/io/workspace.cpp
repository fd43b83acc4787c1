#include "core/io/workspace.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <new>

#include "core/dataset/formats.h"
#include "core/io/atomic_file.h"
#include "core/io/json_fields.h"
#include "core/util/error.h"

namespace furrow::io {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::map<DatasetKind, std::string>& dataset_names() {
  static const std::map<DatasetKind, std::string> names = {{DatasetKind::ImageSet, "image_set"},
                                                           {DatasetKind::StereoPairs, "stereo_pairs"},
                                                           {DatasetKind::CloudFrames, "cloud_frames"},
                                                           {DatasetKind::Video, "video"},
                                                           {DatasetKind::MaskSet, "mask_set"}};
  return names;
}
const std::map<ResultKind, std::string>& result_names() {
  static const std::map<ResultKind, std::string> names = {{ResultKind::Calibration, "calibration"},
                                                          {ResultKind::StereoCalibration, "stereo_calibration"},
                                                          {ResultKind::LidarCalibration, "lidar_calibration"},
                                                          {ResultKind::Preset, "preset"},
                                                          {ResultKind::Evaluation, "evaluation"},
                                                          {ResultKind::Other, "other"}};
  return names;
}

// The capture layer's extension lists (core/dataset/formats.h), so a dropped file is accepted
// exactly when a reader can open it.
bool is_image(const fs::path& p) { return dataset::is_image_file(p); }
bool is_video(const fs::path& p) { return dataset::is_video_file(p); }
bool is_cloud(const fs::path& p) { return dataset::is_cloud_file(p); }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// "left01.jpg" and "right01.jpg" pair up: the same name once "left"/"right" is removed.
std::string pair_key(const fs::path& p, const std::string& side) {
  std::string n = lower(p.filename().string());
  const auto at = n.find(side);
  return at == std::string::npos ? std::string() : n.erase(at, side.size());
}

}  // namespace

std::string to_string(DatasetKind kind) { return dataset_names().at(kind); }
std::string to_string(ResultKind kind) { return result_names().at(kind); }

DatasetKind dataset_kind_from_string(const std::string& s) {
  for (const auto& [k, n] : dataset_names())
    if (n == s) return k;
  throw Error("unknown dataset kind '" + s + "' (expected image_set, stereo_pairs, cloud_frames, video or mask_set)");
}
ResultKind result_kind_from_string(const std::string& s) {
  for (const auto& [k, n] : result_names())
    if (n == s) return k;
  throw Error("unknown result kind '" + s + "'");
}

Workspace Workspace::create(const fs::path& root) {
  Workspace w;
  w.root_ = fs::absolute(root).lexically_normal();
  w.title = w.root_.filename().string();
  w.dirty_ = true;
  return w;
}

json Workspace::to_json() const {
  json j;
  j["format"] = "furrow-workspace";
  j["format_version"] = kFormatVersion;
  j["title"] = title;
  j["datasets"] = json::array();
  for (const Dataset& d : datasets) {
    json jd{{"name", d.name}, {"kind", to_string(d.kind)}, {"files", d.files}, {"meta", d.meta}};
    if (d.kind == DatasetKind::StereoPairs) jd["right_files"] = d.right_files;
    j["datasets"].push_back(jd);
  }
  j["results"] = json::array();
  for (const ResultItem& r : results)
    j["results"].push_back(
        {{"name", r.name}, {"kind", to_string(r.kind)}, {"file", r.file}, {"created_utc", r.created_utc}, {"summary", r.summary}});
  return j;
}

namespace {

// Bounds a manifest must stay within; far above any real workspace, low enough that a hostile file
// cannot make Furrow allocate gigabytes.
constexpr std::uint64_t kMaxManifestBytes = std::uint64_t(64) << 20;
constexpr size_t kMaxDatasets = 100000;
constexpr size_t kMaxResults = 100000;
constexpr size_t kMaxFilesPerDataset = 10000000;

std::string optional_string(const JsonField& parent, const char* key, const std::string& fallback) {
  const std::optional<JsonField> f = parent.find(key);
  return f ? f->str() : fallback;
}

json optional_object(const JsonField& parent, const char* key) {
  const std::optional<JsonField> f = parent.find(key);
  if (!f) return json::object();
  if (!f->json().is_object()) f->fail("must be an object");
  return f->json();
}

std::vector<std::string> optional_strings(const JsonField& parent, const char* key) {
  const std::optional<JsonField> f = parent.find(key);
  return f ? f->strings(kMaxFilesPerDataset) : std::vector<std::string>{};
}

// Fills w's title, datasets and results from the manifest document.
void manifest_from(const JsonField& doc, const std::string& default_title, Workspace& w) {
  if (!doc.json().is_object() || !doc.has("format") || !doc.json()["format"].is_string() ||
      doc["format"].str() != "furrow-workspace")
    throw Error(doc.file() + " is not a Furrow workspace manifest (no \"format\": \"furrow-workspace\")");
  const std::optional<JsonField> version_field = doc.find("format_version");
  if (!version_field) throw Error(doc.file() + " has no format_version");
  const long long version = version_field->integer(1, std::numeric_limits<int>::max());
  if (version > Workspace::kFormatVersion)
    throw Error(doc.file() + " was written by a newer Furrow (format " + std::to_string(version) + ", this build reads up to " +
                std::to_string(Workspace::kFormatVersion) + "); update Furrow");
  w.title = optional_string(doc, "title", default_title);
  for (const JsonField& jd : doc["datasets"].items(kMaxDatasets)) {
    Dataset d;
    d.name = jd["name"].str();
    const JsonField kind = jd["kind"];
    try {
      d.kind = dataset_kind_from_string(kind.str());
    } catch (const Error& e) {
      kind.fail(std::string("is wrong: ") + e.what());
    }
    d.files = optional_strings(jd, "files");
    d.right_files = optional_strings(jd, "right_files");
    d.meta = optional_object(jd, "meta");
    if (d.kind == DatasetKind::StereoPairs && d.right_files.size() != d.files.size())
      jd.fail("(stereo dataset '" + d.name + "') has " + std::to_string(d.files.size()) + " left and " +
              std::to_string(d.right_files.size()) + " right files");
    w.datasets.push_back(std::move(d));
  }
  for (const JsonField& jr : doc["results"].items(kMaxResults)) {
    ResultItem r;
    r.name = jr["name"].str();
    if (const std::optional<JsonField> kind = jr.find("kind")) {
      try {
        r.kind = result_kind_from_string(kind->str());
      } catch (const Error& e) {
        kind->fail(std::string("is wrong: ") + e.what());
      }
    }
    r.file = optional_string(jr, "file", "");
    r.created_utc = optional_string(jr, "created_utc", "");
    r.summary = optional_object(jr, "summary");
    w.results.push_back(std::move(r));
  }
}

// The manifest's bytes. JSON strings are UTF-8; a file name that is not (Linux allows any bytes)
// cannot be stored, and is reported instead of nlohmann's "invalid UTF-8 byte".
std::string manifest_bytes(const Workspace& w, const fs::path& target) {
  try {
    return w.to_json().dump(2) + "\n";
  } catch (const json::type_error&) {
    throw Error("cannot save " + target.string() +
                ": a dataset, result or file name is not valid UTF-8, which JSON cannot hold; rename it and save again");
  }
}

}  // namespace

Workspace Workspace::from_json(const json& j, const fs::path& root) {
  Workspace w;
  w.root_ = fs::absolute(root).lexically_normal();
  const std::string where = (root / kManifestName).string();
  try {
    manifest_from(JsonField(j, where), w.root_.filename().string(), w);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + ". The file was left untouched.");
  } catch (const std::bad_alloc&) {
    throw Error("out of memory while reading " + where + ". The file was left untouched.");
  }
  return w;
}

Workspace Workspace::decode(std::string_view manifest_text, const fs::path& root) {
  const std::string where = (root / kManifestName).string();
  json j;
  try {
    j = parse_json_text(manifest_text, where);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + ". The file was left untouched; fix it by hand or restore workspace.json.bak.");
  }
  return from_json(j, root);
}

Workspace Workspace::load(const fs::path& root) {
  const fs::path manifest = root / kManifestName;
  std::error_code ec;
  if (!fs::exists(manifest, ec)) throw Error("no " + std::string(kManifestName) + " in " + root.string() + ": not a workspace folder");
  return decode(read_file(manifest, kMaxManifestBytes), root);
}

Workspace Workspace::load_recovering(const fs::path& root, bool* recovered) {
  if (recovered) *recovered = false;
  const fs::path autosave = root / kAutosaveName;
  std::error_code ec;
  if (fs::exists(autosave, ec) && fs::exists(root / kManifestName, ec) &&
      fs::last_write_time(autosave, ec) > fs::last_write_time(root / kManifestName, ec)) {
    try {
      Workspace w = decode(read_file(autosave, kMaxManifestBytes), root);
      w.dirty_ = true;
      if (recovered) *recovered = true;
      return w;
    } catch (const std::exception&) {
      // A damaged autosave is not worth failing for: the manifest is the document.
    }
  }
  return load(root);
}

void Workspace::save() {
  const fs::path manifest = manifest_path();
  std::error_code ec;
  fs::create_directories(root_, ec);
  if (ec) throw Error("cannot save " + manifest.string() + ": cannot create the folder (" + ec.message() + ")");
  if (fs::exists(manifest, ec)) fs::copy_file(manifest, root_ / "workspace.json.bak", fs::copy_options::overwrite_existing, ec);
  write_file_atomic(manifest, manifest_bytes(*this, manifest));
  fs::remove(root_ / kAutosaveName, ec);
  dirty_ = false;
}

void Workspace::autosave() const { write_file_atomic(root_ / kAutosaveName, manifest_bytes(*this, root_ / kAutosaveName)); }

void Workspace::save_as(const fs::path& new_root_in) {
  const fs::path new_root = fs::absolute(new_root_in).lexically_normal();
  auto rebase = [&](std::string& f) {
    if (f.empty() || fs::path(f).is_absolute()) return;
    f = (root_ / f).lexically_normal().lexically_relative(new_root).string();
  };
  for (Dataset& d : datasets) {
    for (std::string& f : d.files) rebase(f);
    for (std::string& f : d.right_files) rebase(f);
    if (d.meta.contains("truth") && d.meta["truth"].is_string()) {
      std::string t = d.meta["truth"];
      rebase(t);
      d.meta["truth"] = t;
    }
  }
  for (ResultItem& r : results) rebase(r.file);
  root_ = new_root;
  save();
}

fs::path Workspace::resolve(const std::string& file) const {
  const fs::path p(file);
  return p.is_absolute() ? p : (root_ / p).lexically_normal();
}

std::string Workspace::relative(const fs::path& file) const {
  const fs::path abs = fs::absolute(file).lexically_normal();
  const fs::path rel = abs.lexically_relative(root_);
  // Outside the workspace folder: keep the absolute path rather than a chain of "../".
  if (rel.empty() || *rel.begin() == "..") return abs.string();
  return rel.string();
}

std::string Workspace::unique_name(const std::string& wanted, bool dataset, std::optional<size_t> except) const {
  auto taken = [&](const std::string& n) {
    const size_t count = dataset ? datasets.size() : results.size();
    for (size_t i = 0; i < count; ++i)
      if (i != except && (dataset ? datasets[i].name : results[i].name) == n) return true;
    return false;
  };
  if (!taken(wanted)) return wanted;
  for (int i = 2;; ++i) {
    std::string n = wanted + " (" + std::to_string(i) + ")";
    if (!taken(n)) return n;
  }
}

Dataset& Workspace::add_dataset(Dataset dataset) {
  require(!dataset.name.empty(), "a dataset needs a name");
  dataset.name = unique_name(dataset.name, true);
  datasets.push_back(std::move(dataset));
  dirty_ = true;
  return datasets.back();
}

ResultItem& Workspace::add_result(ResultItem item) {
  require(!item.name.empty(), "a result needs a name");
  item.name = unique_name(item.name, false);
  if (item.created_utc.empty()) {
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    item.created_utc = buf;
  }
  results.push_back(std::move(item));
  dirty_ = true;
  return results.back();
}

std::vector<std::string> Workspace::add_files(const std::vector<fs::path>& files) {
  std::vector<fs::path> images, clouds;
  std::vector<std::string> created;
  for (const fs::path& f : files) {
    std::error_code dir_ec;
    if (fs::is_directory(f, dir_ec)) {
      std::vector<fs::path> inside;
      std::error_code ec;
      for (fs::directory_iterator it(f, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec) && (is_image(it->path()) || is_cloud(it->path()) || is_video(it->path())))
          inside.push_back(it->path());
      if (ec) throw Error("cannot list folder " + f.string() + ": " + ec.message());
      std::sort(inside.begin(), inside.end());
      require(!inside.empty(), "folder " + f.string() + " holds no images, clouds (.pcd) or videos");
      for (const std::string& n : add_files(inside)) created.push_back(n);
      continue;
    }
    if (is_image(f))
      images.push_back(f);
    else if (is_cloud(f))
      clouds.push_back(f);
    else if (is_video(f)) {
      Dataset d;
      d.name = f.stem().string();
      d.kind = DatasetKind::Video;
      d.files = {relative(f)};
      created.push_back(add_dataset(std::move(d)).name);
    } else {
      throw Error("cannot add " + f.string() + ": not an image (.png .jpg .bmp .tif), a point cloud (.pcd) or a video");
    }
  }
  if (!images.empty()) {
    std::sort(images.begin(), images.end());
    std::map<std::string, fs::path> lefts, rights;
    for (const fs::path& p : images) {
      if (std::string k = pair_key(p, "left"); !k.empty()) lefts[k] = p;
      if (std::string k = pair_key(p, "right"); !k.empty()) rights[k] = p;
    }
    const bool stereo = !lefts.empty() && lefts.size() == rights.size() && lefts.size() * 2 == images.size() &&
                        std::all_of(lefts.begin(), lefts.end(), [&](const auto& kv) { return rights.count(kv.first) > 0; });
    Dataset d;
    d.name = images.front().parent_path().filename().string();
    if (d.name.empty()) d.name = "images";
    if (stereo) {
      d.kind = DatasetKind::StereoPairs;
      for (const auto& [k, p] : lefts) {
        d.files.push_back(relative(p));
        d.right_files.push_back(relative(rights.at(k)));
      }
    } else {
      d.kind = DatasetKind::ImageSet;
      for (const fs::path& p : images) d.files.push_back(relative(p));
    }
    created.push_back(add_dataset(std::move(d)).name);
  }
  if (!clouds.empty()) {
    std::sort(clouds.begin(), clouds.end());
    Dataset d;
    d.name = clouds.front().parent_path().filename().string() + " clouds";
    d.kind = DatasetKind::CloudFrames;
    for (const fs::path& p : clouds) d.files.push_back(relative(p));
    created.push_back(add_dataset(std::move(d)).name);
  }
  return created;
}

void Workspace::rename_dataset(size_t index, const std::string& new_name) {
  require(index < datasets.size(), "no dataset " + std::to_string(index));
  require(!new_name.empty(), "a dataset name cannot be empty");
  if (datasets[index].name == new_name) return;
  datasets[index].name = unique_name(new_name, true, index);
  dirty_ = true;
}
void Workspace::remove_dataset(size_t index) {
  require(index < datasets.size(), "no dataset " + std::to_string(index));
  datasets.erase(datasets.begin() + static_cast<long>(index));
  dirty_ = true;
}
void Workspace::rename_result(size_t index, const std::string& new_name) {
  require(index < results.size(), "no result " + std::to_string(index));
  require(!new_name.empty(), "a result name cannot be empty");
  if (results[index].name == new_name) return;
  results[index].name = unique_name(new_name, false, index);
  dirty_ = true;
}
void Workspace::remove_result(size_t index) {
  require(index < results.size(), "no result " + std::to_string(index));
  results.erase(results.begin() + static_cast<long>(index));
  dirty_ = true;
}
std::optional<size_t> Workspace::find_dataset(const std::string& name) const {
  for (size_t i = 0; i < datasets.size(); ++i)
    if (datasets[i].name == name) return i;
  return std::nullopt;
}

fs::path default_demo_dir() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) return fs::path(xdg) / "furrow" / "demo";
  const char* home = std::getenv("HOME");
  return fs::path(home && *home ? home : "/tmp") / ".local" / "share" / "furrow" / "demo";
}

}  // namespace furrow::io
