// The reader behind each fuzz target; see fuzz_entries.h.
#include "tests/fuzz/fuzz_entries.h"

#include <string_view>

#include "core/calib/lidar_image.h"
#include "core/cloud/cloud_file.h"
#include "core/cloud/pcd_io.h"
#include "core/cloud/ply_io.h"
#include "core/io/calibration_file.h"
#include "core/io/extrinsic_file.h"
#include "core/io/workspace.h"
#include "core/io/yolo_file.h"
#include "core/seg/preset_io.h"
#include "core/util/error.h"

namespace furrow::fuzz {
namespace {

std::string_view view(const std::uint8_t* d, std::size_t n) { return {reinterpret_cast<const char*>(d), n}; }

// Runs `f`, swallowing only the errors a reader is allowed to throw.
template <class F>
void guarded(F&& f) {
  try {
    f();
  } catch (const Error&) {
  }
}

void pcd(const std::uint8_t* d, std::size_t n) {
  guarded([&] {
    cloud::CloudReadOptions o;
    o.skip_non_finite = n % 2 == 1;  // both policies, chosen by the input
    cloud::decode_pcd_file(view(d, n), "fuzz.pcd", o);
  });
}
void ply(const std::uint8_t* d, std::size_t n) {
  guarded([&] { cloud::decode_ply(view(d, n), "fuzz.ply"); });
}
void kitti(const std::uint8_t* d, std::size_t n) {
  guarded([&] { cloud::decode_kitti_bin(view(d, n), "fuzz.bin"); });
}
void cloud_sniff(const std::uint8_t* d, std::size_t n) {
  guarded([&] { cloud::decode_cloud(view(d, n), "fuzz.cloud"); });
}

void yolo(const std::uint8_t* d, std::size_t n) {
  guarded([&] { io::decode_yolo(view(d, n), 1920, 1080, "fuzz.txt"); });
}

void calibration(const std::uint8_t* d, std::size_t n) {
  guarded([&] { io::decode_calibration(std::string(view(d, n)), "fuzz.yaml"); });
}
void workspace(const std::uint8_t* d, std::size_t n) {
  guarded([&] { io::Workspace::decode(view(d, n), "/nonexistent/fuzz-workspace"); });
}
void preset(const std::uint8_t* d, std::size_t n) {
  guarded([&] { seg::decode_preset(std::string(view(d, n)), "fuzz-preset.yaml"); });
}
void extrinsic(const std::uint8_t* d, std::size_t n) {
  guarded([&] {
    const io::ExtrinsicRecord r = io::decode_extrinsic(std::string(view(d, n)), "fuzz-extrinsic");
    // What was accepted must also be writable and read back (the export path).
    for (io::ExtrinsicFormat f : {io::ExtrinsicFormat::Yaml, io::ExtrinsicFormat::Tf, io::ExtrinsicFormat::Urdf})
      io::decode_extrinsic(io::encode_extrinsic(r, f), "round trip");
  });
}
void image_corners(const std::uint8_t* d, std::size_t n) {
  guarded([&] { calib::parse_image_corners(std::string(view(d, n)), "fuzz-corners.json"); });
}

}  // namespace

const std::vector<Target>& targets() {
  static const std::vector<Target> kTargets = {  // immutable table
      {"pcd", pcd},
      {"ply", ply},
      {"kitti", kitti},
      {"cloud", cloud_sniff},
      {"yolo", yolo},
      {"calibration", calibration},
      {"workspace", workspace},
      {"preset", preset},
      {"extrinsic", extrinsic},
      {"image_corners", image_corners},
  };
  return kTargets;
}

bool run(const std::string& name, const std::uint8_t* data, std::size_t size) {
  for (const Target& t : targets())
    if (t.name == name) {
      t.entry(data, size);
      return true;
    }
  return false;
}

}  // namespace furrow::fuzz
