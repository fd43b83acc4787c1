// Mono and stereo capture sets: plan the views, render each camera's shot, write PNGs and the
// truth file. Rendering is parallel inside each image; views run in order so output is
// deterministic.
#include "core/synth/capture_set.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "core/io/atomic_file.h"
#include "core/synth/board_renderer.h"
#include "core/synth/ray_map.h"
#include "core/synth/seeding.h"
#include "core/util/timing.h"

namespace furrow::synth {

camera::Intrinsics default_camera() {
  camera::Intrinsics in;
  in.model = camera::Model::Pinhole;
  in.width = 1280;
  in.height = 720;
  in.fx = 915.3;
  in.fy = 914.1;
  in.cx = 642.7;
  in.cy = 357.9;
  in.dist = {-0.21, 0.12, 0.0008, -0.0005, -0.03};
  return in;
}

camera::Intrinsics default_right_camera() {
  camera::Intrinsics in = default_camera();
  in.fx = 918.8;
  in.fy = 917.2;
  in.cx = 637.4;
  in.cy = 362.1;
  in.dist = {-0.205, 0.115, -0.0006, 0.0004, -0.028};
  return in;
}

camera::Intrinsics resized(const camera::Intrinsics& base, int width, int height) {
  require(width >= 64 && height >= 48 && width <= 8192 && height <= 8192,
          "image size " + std::to_string(width) + "x" + std::to_string(height) + " is outside 64x48 .. 8192x8192");
  camera::Intrinsics in = base;
  const double s = static_cast<double>(width) / base.width;
  in.width = width;
  in.height = height;
  in.fx *= s;
  in.fy *= s;
  in.cx = (base.cx + 0.5) * s - 0.5;
  in.cy = (base.cy + 0.5 - base.height / 2.0) * s + height / 2.0 - 0.5;
  return in;
}

camera::Intrinsics as_fisheye(const camera::Intrinsics& pinhole) {
  camera::Intrinsics in = pinhole;
  in.model = camera::Model::Fisheye;
  in.fx *= 0.6;
  in.fy *= 0.6;
  in.dist = {-0.012, 0.025, -0.011, 0.002, 0.0};
  return in;
}

camera::Pose default_right_from_left() {
  // Toe-in and roll of well under a degree, as a machined stereo bar has; 12 cm baseline.
  return camera::Pose::from_rotation_vector({0.004, -0.012, 0.003}, {-0.12, 0.0008, -0.0015});
}

std::string SetReport::summary() const {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << "wrote " << views << " views (" << images << " images) and " << truth_file.filename().string() << " to "
    << folder.string() << " in " << total_ms / 1000.0 << " s (render " << render_ms / 1000.0 << " s, write "
    << write_ms / 1000.0 << " s)";
  return s.str();
}

namespace {

CameraShot shoot(const RayMap& rays, const Chessboard& board, const std::optional<camera::Pose>& cam_from_board,
                 const cv::Mat& backdrop, const ImagingOptions& imaging, std::uint64_t noise_seed) {
  CameraShot shot;
  shot.image = render_board_image(rays, board, cam_from_board, backdrop, imaging, noise_seed);
  shot.camera_from_board = cam_from_board;
  if (cam_from_board) {
    shot.corners = project_corners(rays.intrinsics(), board, *cam_from_board);
    for (const cv::Point2d& c : shot.corners)
      if (c.x >= 0 && c.y >= 0 && c.x <= rays.width() - 1 && c.y <= rays.height() - 1) ++shot.corners_inside;
  }
  return shot;
}

struct RigSpec {
  std::vector<RigCamera> cameras;
  std::vector<std::string> prefixes;
};

void generate(const RigSpec& rig, const Chessboard& board, const ImagingOptions& imaging,
              const ViewPlanOptions& plan_options, std::uint64_t seed, const Progress& progress,
              const std::function<void(SimulatedView&&)>& sink) {
  imaging.validate();
  board.validate();
  progress.report(0, "planning views");
  const std::vector<PlannedView> plan = plan_views(plan_options, board, rig.cameras, mix_seed(seed));
  std::vector<RayMap> rays;
  for (const RigCamera& c : rig.cameras) rays.emplace_back(c.intrinsics);
  const Backdrop backdrop(mix_seed(seed + 1));
  std::vector<cv::Mat> backdrops;
  for (size_t c = 0; c < rig.cameras.size(); ++c)
    backdrops.push_back(backdrop.seen_from(rig.cameras[c].camera_from_reference.rotation.transpose()).render(rays[c]));
  for (size_t i = 0; i < plan.size(); ++i) {
    progress.check();
    progress.report(static_cast<double>(i) / static_cast<double>(plan.size()), "rendering view " + std::to_string(i));
    const PlannedView& p = plan[i];
    SimulatedView view;
    view.index = static_cast<int>(i);
    view.kind = p.kind;
    view.exposure = p.exposure;
    view.motion_blur_px = p.motion_blur_px;
    ImagingOptions im = imaging;
    im.exposure *= p.exposure;
    im.motion_blur_px = p.motion_blur_px;
    im.motion_blur_angle_deg = p.motion_blur_angle_deg;
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      std::optional<camera::Pose> cam_from_board;
      if (p.reference_from_board) cam_from_board = rig.cameras[c].camera_from_reference * *p.reference_from_board;
      CameraShot shot = shoot(rays[c], board, cam_from_board, backdrops[c], im, mix_seed(seed * 1315423911ULL + i * 16 + c));
      shot.file = numbered_file(rig.prefixes[c], view.index, ".png");
      view.shots.push_back(std::move(shot));
    }
    sink(std::move(view));
  }
  progress.report(1, "done");
}

RigSpec mono_rig(const MonoSetOptions& o) { return {{{o.camera, camera::Pose()}}, {"view_"}}; }
RigSpec stereo_rig(const StereoSetOptions& o) {
  return {{{o.left, camera::Pose()}, {o.right, o.right_from_left}}, {"left_", "right_"}};
}

cv::Mat pose_mat(const camera::Pose& p) { return cv::Mat(p.cv_matrix()); }

void write_view_common(cv::FileStorage& fs, const SimulatedView& v) {
  fs << "index" << v.index;
  fs << "kind" << to_string(v.kind);
  fs << "exposure" << v.exposure;
  if (v.kind == CaptureKind::MotionBlur) fs << "motion_blur_px" << v.motion_blur_px;
}

void write_shot(cv::FileStorage& fs, const CameraShot& s, const std::string& prefix) {
  fs << prefix + "file" << s.file;
  if (s.camera_from_board) {
    fs << prefix + "from_board" << pose_mat(*s.camera_from_board);
    const Eigen::Vector3d r = s.camera_from_board->rotation_vector();
    fs << prefix + "rvec" << cv::Mat(cv::Vec3d(r.x(), r.y(), r.z()));
    fs << prefix + "tvec" << cv::Mat(s.camera_from_board->cv_translation());
    fs << prefix + "corners_inside" << s.corners_inside;
    fs << prefix + "corners" << corners_mat(s.corners);
  }
}

void finish_truth(cv::FileStorage& fs, const std::filesystem::path& path) {
  const std::string text = fs.releaseAndGetString();
  io::write_file_atomic(path, text);
}

void prepare_folder(const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  require(!ec && std::filesystem::is_directory(out),
          "cannot create output folder " + out.string() + (ec ? ": " + ec.message() : ""));
}

}  // namespace

void write_intrinsics(cv::FileStorage& fs, const camera::Intrinsics& cam, const std::string& matrix_key,
                      const std::string& distortion_key) {
  fs << matrix_key << cv::Mat(cam.camera_matrix());
  fs << distortion_key << cam.distortion_coefficients();
}

void write_board(cv::FileStorage& fs, const Chessboard& board) {
  fs << "board_width" << board.cols;
  fs << "board_height" << board.rows;
  fs << "square_size" << board.square_size_m;
  fs << "board_margin" << board.margin_m;
}

cv::Mat corners_mat(const std::vector<cv::Point2d>& corners) {
  cv::Mat m(static_cast<int>(corners.size()), 2, CV_64F);
  for (int i = 0; i < m.rows; ++i) {
    m.at<double>(i, 0) = corners[static_cast<size_t>(i)].x;
    m.at<double>(i, 1) = corners[static_cast<size_t>(i)].y;
  }
  return m;
}

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  require(cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1}), "cannot encode " + path.string());
  io::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void generate_mono_views(const MonoSetOptions& o, const Progress& progress,
                         const std::function<void(SimulatedView&&)>& sink) {
  generate(mono_rig(o), o.board, o.imaging, o.plan, o.seed, progress, sink);
}

void generate_stereo_views(const StereoSetOptions& o, const Progress& progress,
                           const std::function<void(SimulatedView&&)>& sink) {
  generate(stereo_rig(o), o.board, o.imaging, o.plan, o.seed, progress, sink);
}

namespace {

template <typename WriteHeader>
SetReport write_set(const RigSpec& rig, const Chessboard& board, const ImagingOptions& imaging,
                    const ViewPlanOptions& plan, std::uint64_t seed, const std::filesystem::path& out,
                    const Progress& progress, const WriteHeader& write_header) {
  Stopwatch total;
  prepare_folder(out);
  SetReport report;
  report.folder = out;
  report.truth_file = out / "truth.yaml";
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "generator" << "furrow synth";
  fs << "seed" << std::to_string(seed);
  write_header(fs);
  write_board(fs, board);
  fs << "views" << "[";
  Stopwatch render;
  double write_ms = 0;
  generate(rig, board, imaging, plan, seed, progress, [&](SimulatedView&& v) {
    Stopwatch w;
    fs << "{";
    write_view_common(fs, v);
    for (size_t c = 0; c < v.shots.size(); ++c) {
      write_png(out / v.shots[c].file, v.shots[c].image);
      ++report.images;
      const std::string prefix = rig.cameras.size() == 1 ? "camera_" : (c == 0 ? "left_" : "right_");
      write_shot(fs, v.shots[c], prefix);
    }
    fs << "}";
    ++report.views;
    write_ms += w.elapsed_ms();
  });
  fs << "]";
  finish_truth(fs, report.truth_file);
  report.total_ms = total.elapsed_ms();
  report.write_ms = write_ms;
  report.render_ms = render.elapsed_ms() - write_ms;
  return report;
}

}  // namespace

SetReport write_mono_set(const MonoSetOptions& o, const std::filesystem::path& out, const Progress& progress) {
  return write_set(mono_rig(o), o.board, o.imaging, o.plan, o.seed, out, progress, [&](cv::FileStorage& fs) {
    fs << "camera_model" << camera::to_string(o.camera.model);
    fs << "image_width" << o.camera.width;
    fs << "image_height" << o.camera.height;
    write_intrinsics(fs, o.camera, "camera_matrix", "distortion_coefficients");
  });
}

SetReport write_stereo_set(const StereoSetOptions& o, const std::filesystem::path& out, const Progress& progress) {
  return write_set(stereo_rig(o), o.board, o.imaging, o.plan, o.seed, out, progress, [&](cv::FileStorage& fs) {
    fs << "camera_model" << camera::to_string(o.left.model);
    fs << "image_width" << o.left.width;
    fs << "image_height" << o.left.height;
    fs << "right_image_width" << o.right.width;
    fs << "right_image_height" << o.right.height;
    write_intrinsics(fs, o.left, "M1", "D1");
    write_intrinsics(fs, o.right, "M2", "D2");
    fs << "R" << cv::Mat(o.right_from_left.cv_rotation());
    fs << "T" << cv::Mat(o.right_from_left.cv_translation());
    fs << "right_from_left" << pose_mat(o.right_from_left);
  });
}

}  // namespace furrow::synth
