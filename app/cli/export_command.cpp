// `furrow export --in FILE --format opencv|ros|kalibr|json --out FILE`: converts any calibration
// file Furrow reads into the format a robot's software loads.
#include <iostream>

#include "app/cli/command.h"
#include "core/io/calibration_file.h"

namespace furrow::app {

void add_export_command(CLI::App& root, CommandContext& context) {
  auto* cmd = root.add_subcommand("export", "Convert a calibration file to OpenCV, ROS camera_info, Kalibr or JSON");
  auto in = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("--in", *in, "Calibration file (OpenCV YAML/XML/JSON, ROS, Kalibr or Furrow JSON)")->required();
  cmd->add_option("--format", *format, "opencv | ros | kalibr | json")->required()->check(CLI::IsMember({"opencv", "ros", "kalibr", "json"}));
  cmd->add_option("--out", *out, "Output file")->required();
  cmd->callback([&context, in, format, out] {
    const io::CalibrationRecord record = io::read_calibration(*in);
    const io::WriteReport report = io::write_calibration(record, io::format_from_name(*format), *out);
    const camera::Intrinsics& c = record.cam0.intrinsics;
    std::cout << (record.stereo ? "stereo" : "mono") << " calibration, " << c.width << "x" << c.height << ", fx " << c.fx
              << " px, RMS " << record.pixel_rms << " px\n";
    for (const std::string& n : report.notes) std::cout << "note: " << n << "\n";
    for (const auto& f : report.files) std::cout << "wrote " << f.string() << " (" << *format << ")\n";
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
