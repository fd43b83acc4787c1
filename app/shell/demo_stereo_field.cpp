#include "app/shell/demo_stereo_field.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "core/io/calibration_file.h"
#include "core/synth/stereo_field.h"
#include "core/util/error.h"

namespace furrow::app {

namespace fs = std::filesystem;

namespace {

constexpr double kDepthPerMetre = 1000;  // millimetres: 1 mm steps, up to 65.5 m

void write_png(const fs::path& file, const cv::Mat& image) {
  if (!cv::imwrite(file.string(), image)) throw Error("cannot write " + file.string());
}

}  // namespace

io::CalibrationRecord field_rig(const synth::StereoField& f) {
  io::CalibrationRecord rec;
  rec.stereo = true;
  const cv::Matx33d K(f.focal_px, 0, f.principal_px.x, 0, f.focal_px, f.principal_px.y, 0, 0, 1);
  for (io::CameraRecord* c : {&rec.cam0, &rec.cam1})
    c->intrinsics = camera::Intrinsics::from_opencv(camera::Model::Pinhole, f.left.cols, f.left.rows, K, cv::Mat::zeros(1, 5, CV_64F));
  rec.cam0.name = "left";
  rec.cam1.name = "right";
  rec.T = cv::Vec3d(-f.baseline_m, 0, 0);
  rec.rectification.R1 = rec.rectification.R2 = cv::Matx33d::eye();
  rec.rectification.P1 = cv::Matx34d(f.focal_px, 0, f.principal_px.x, 0, 0, f.focal_px, f.principal_px.y, 0, 0, 0, 1, 0);
  rec.rectification.P2 = rec.rectification.P1;
  rec.rectification.P2(0, 3) = -f.focal_px * f.baseline_m;
  rec.rectification.size = f.left.size();
  return rec;
}

void add_stereo_field_demo(io::Workspace& w, const fs::path& folder, int demo_version) {
  fs::create_directories(folder);
  io::Dataset d;
  d.name = "simulated stereo field";
  d.kind = io::DatasetKind::StereoPairs;
  nlohmann::json truth = nlohmann::json::array();
  // Two scenes: the obstacle board at 4 m and at 2.5 m, other texture and noise.
  const double obstacle_depth_m[] = {4.0, 2.5};
  io::CalibrationRecord rig;
  for (int i = 0; i < 2; ++i) {
    synth::StereoFieldOptions o;
    o.seed = static_cast<uint64_t>(i + 1);
    o.obstacle_depth_m = obstacle_depth_m[i];
    const synth::StereoField f = synth::make_stereo_field(o);
    char stem[32];
    std::snprintf(stem, sizeof stem, "field_%03d_", i);
    cv::Mat depth(f.depth_m.size(), CV_16U, cv::Scalar(0));
    for (int y = 0; y < depth.rows; ++y)
      for (int x = 0; x < depth.cols; ++x) {
        const double z = f.depth_m.at<float>(y, x) * kDepthPerMetre;
        if (std::isfinite(z) && z > 0 && z <= 65535) depth.at<uint16_t>(y, x) = static_cast<uint16_t>(std::lround(z));
      }
    write_png(folder / (std::string(stem) + "left.png"), f.left);
    write_png(folder / (std::string(stem) + "right.png"), f.right);
    write_png(folder / (std::string(stem) + "depth.png"), depth);
    d.files.push_back(w.relative(folder / (std::string(stem) + "left.png")));
    d.right_files.push_back(w.relative(folder / (std::string(stem) + "right.png")));
    truth.push_back(w.relative(folder / (std::string(stem) + "depth.png")));
    if (i == 0) rig = field_rig(f);
  }
  const fs::path rig_file = folder / "rig_stereo.yaml";
  io::write_calibration(rig, io::Format::OpenCv, rig_file);
  io::ResultItem r;
  r.name = "simulated field rig (truth)";
  r.kind = io::ResultKind::StereoCalibration;
  r.file = w.relative(rig_file);
  r.summary = {{"baseline_m", std::abs(rig.T[0])}, {"focal_px", rig.rectification.P1(0, 0)}};
  w.add_result(r);
  d.meta = {{kTruthDepthKey, truth}, {kTruthDepthScaleKey, kDepthPerMetre}, {kCalibrationKey, r.name},
            {"demo_version", demo_version}};
  w.add_dataset(d);
}

}  // namespace furrow::app
