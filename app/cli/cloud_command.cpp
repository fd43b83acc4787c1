// `furrow cloud info|convert`: what a point-cloud file holds, and conversion between the formats
// Furrow reads and writes (PCD ascii/binary/binary_compressed, PLY, KITTI .bin).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <limits>

#include "app/cli/command.h"
#include "core/cloud/cloud_file.h"

namespace furrow::app {
namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

void print_info(const cloud::CloudReadResult& r) {
  const cloud::CloudFileInfo& i = r.info;
  std::cout << "format " << i.format << " (" << i.encoding << "), " << i.fields.size() << " fields\n";
  if (i.height > 1) std::cout << "organised " << i.width << " x " << i.height << "\n";
  if (i.skipped_non_finite > 0) std::cout << "skipped " << i.skipped_non_finite << " points with NaN or infinite values\n";
  if (!r.cloud.empty()) {
    float lo[3], hi[3];
    for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<float>::max(), hi[k] = -lo[k];
    unsigned rings_max = 0;
    for (const cloud::LidarPoint& p : r.cloud.points) {
      const float v[3] = {p.x, p.y, p.z};
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
      rings_max = std::max<unsigned>(rings_max, p.ring);
    }
    char buf[256];
    std::snprintf(buf, sizeof buf, "bounds_m x %.3f..%.3f y %.3f..%.3f z %.3f..%.3f\n", lo[0], hi[0], lo[1], hi[1], lo[2],
                  hi[2]);
    std::cout << buf;
    if (r.cloud.has_ring) std::cout << "rings 0.." << rings_max << "\n";
  }
  std::cout << "points=" << r.cloud.size() << " fields=" << joined(i.fields) << "\n";
}

}  // namespace

void add_cloud_command(CLI::App& root, CommandContext& context) {
  CLI::App& group = subcommand_group(root, "cloud", "Point clouds: inspect and convert PCD, PLY and KITTI .bin files");

  auto* info = group.add_subcommand("info", "Print a cloud file's format, fields, size and bounds");
  auto path = std::make_shared<std::string>();
  auto skip_nan = std::make_shared<bool>(false);
  info->add_option("--cloud", *path, "Cloud file (.pcd, .ply, .bin)")->required();
  info->add_flag("--skip-nan", *skip_nan, "Skip points with NaN coordinates (organised clouds) instead of refusing");
  info->callback([&context, path, skip_nan] {
    cloud::CloudReadOptions o;
    o.skip_non_finite = *skip_nan;
    print_info(cloud::read_cloud(*path, o));
    context.exit_code = 0;
  });

  auto* convert = group.add_subcommand("convert", "Convert a cloud file; the output format follows --out's extension");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto encoding = std::make_shared<std::string>("binary");
  auto skip = std::make_shared<bool>(false);
  convert->add_option("--cloud", *in, "Input cloud file")->required();
  convert->add_option("--out", *out, "Output file (.pcd, .ply, .bin)")->required();
  convert->add_option("--encoding", *encoding, "ascii | binary | binary_compressed (PCD only)")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}));
  convert->add_flag("--skip-nan", *skip, "Drop points with NaN coordinates instead of refusing");
  convert->callback([&context, in, out, encoding, skip] {
    cloud::CloudReadOptions o;
    o.skip_non_finite = *skip;
    const cloud::CloudReadResult r = cloud::read_cloud(*in, o);
    cloud::write_cloud(*out, r.cloud, *encoding);
    std::cout << "wrote " << *out << " (" << r.cloud.size() << " points)\n";
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
