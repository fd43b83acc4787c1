// `furrow export --in FILE --format opencv|ros|kalibr|json|tf|urdf|yaml --out FILE`: converts any
// calibration or camera-LiDAR extrinsic file Furrow reads into the format a robot's software loads.
// Which of the two the input is, is told by its content (core/io/extrinsic_file.h).
#include <iostream>

#include "app/cli/command.h"
#include "core/io/atomic_file.h"
#include "core/io/calibration_file.h"
#include "core/io/extrinsic_file.h"
#include "core/util/error.h"

namespace furrow::app {

void add_export_command(CLI::App& root, CommandContext& context) {
  auto* cmd = root.add_subcommand(
      "export", "Convert a calibration to OpenCV, ROS camera_info, Kalibr or JSON, or an extrinsic to TF, URDF, YAML or JSON");
  auto in = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("--in", *in,
                  "Calibration file (OpenCV YAML/XML/JSON, ROS, Kalibr or Furrow JSON) or camera_from_lidar extrinsic "
                  "(YAML, JSON, TF line, URDF)")
      ->required();
  cmd->add_option("--format", *format,
                  "Calibrations: opencv | ros | kalibr | json. Extrinsics: tf (x y z qx qy qz qw parent child, as "
                  "static_transform_publisher takes) | urdf (a fixed joint) | yaml | json")
      ->required()
      ->check(CLI::IsMember({"opencv", "ros", "kalibr", "json", "tf", "urdf", "yaml"}));
  cmd->add_option("--out", *out, "Output file")->required();
  cmd->callback([&context, in, format, out] {
    if (io::looks_like_extrinsic(io::read_file(*in, io::kMaxCalibrationFileBytes))) {
      const io::ExtrinsicRecord e = io::read_extrinsic(*in);
      const std::string f = *format == "opencv" ? "yaml" : *format;
      if (f == "ros" || f == "kalibr")
        throw Error(*in + " is a camera-LiDAR extrinsic: export it as tf, urdf, yaml or json");
      io::write_extrinsic(e, io::extrinsic_format_from_name(f), *out);
      const Eigen::Vector3d t = e.camera_from_lidar.translation;
      std::cout << "camera_from_lidar " << e.parent_frame << " <- " << e.child_frame << ", t = " << t.x() << " " << t.y()
                << " " << t.z() << " m\nwrote " << *out << " (" << f << ")\n";
      context.exit_code = 0;
      return;
    }
    if (*format == "tf" || *format == "urdf" || *format == "yaml")
      throw Error(*in + " is a camera calibration; --format " + *format +
                  " is for camera_from_lidar extrinsics (use opencv, ros, kalibr or json)");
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
