// The Camera-LiDAR panel's targetless check / refine section; see camera_lidar_refine.h.
#include "app/panels/camera_lidar_refine.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "app/panels/calibration_common.h"
#include "app/shell/icons.h"
#include "core/cloud/cloud_file.h"
#include "core/dataset/formats.h"
#include "core/util/error.h"

namespace furrow::app {

calib::LidarRefineResult run_camera_lidar_refine(const CameraLidarRefineRequest& r, const Progress& progress) {
  require(!r.images.empty() && r.images.size() == r.clouds.size(), "the dataset has no image + cloud pairs to check the extrinsic on");
  const size_t n = r.images.size(), take = std::min(n, static_cast<size_t>(std::max(1, r.max_frames)));
  std::vector<calib::LidarRefineFrame> frames;
  cloud::CloudReadOptions read;
  read.skip_non_finite = true;  // as the overlay reads them
  for (size_t k = 0; k < take; ++k) {
    progress.check();
    const size_t i = take == 1 ? 0 : k * (n - 1) / (take - 1);
    progress.report(0.2 * static_cast<double>(k) / static_cast<double>(take), "reading " + r.images[i].filename().string());
    calib::LidarRefineFrame f;
    f.name = r.images[i].filename().string() + " + " + r.clouds[i].filename().string();
    f.image = dataset::read_image_bgr(r.images[i]);
    f.cloud = cloud::read_cloud(r.clouds[i], read).cloud;
    frames.push_back(std::move(f));
  }
  return calib::refine_camera_lidar(r.intrinsics, r.camera_from_lidar, frames, {}, progress.sub(0.2, 1.0));
}

void CameraLidarRefineSection::start(AppContext& context, CameraLidarRefineRequest request) {
  const int serial = ++serial_;
  error_.clear();
  AppContext* ctx = &context;
  job_id_ = context.jobs.submit("Camera-LiDAR check / refine extrinsic",
                                [this, ctx, request, serial](const Progress& progress) -> JobRunner::UiContinuation {
    std::shared_ptr<const calib::LidarRefineResult> result;
    std::string error;
    try {
      result = std::make_shared<calib::LidarRefineResult>(run_camera_lidar_refine(request, progress));
    } catch (const Cancelled&) {
      error = "cancelled";
    } catch (const Error& e) {
      error = e.what();
    }
    return [this, ctx, result, error, serial] {
      if (serial != serial_) return;  // another dataset, or a newer check
      job_id_ = 0;
      error_ = error;
      if (!error.empty()) {
        if (error != "cancelled") ctx->log.error("check / refine extrinsic: " + error);
        return;
      }
      result_ = result;
      show_refined_ = true;
      fresh_ = true;
      ctx->log.info("check / refine extrinsic: " + calib::to_string(result->verdict) + ": " + result->reason);
    };
  });
}

void CameraLidarRefineSection::reset() {
  ++serial_;
  job_id_ = 0;
  result_.reset();
  error_.clear();
}

camera::Pose CameraLidarRefineSection::overlay_pose(const camera::Pose& current) const {
  return showing_refined() ? result_->refined_camera_from_lidar : current;
}

CameraLidarRefineSection::Action CameraLidarRefineSection::draw(AppContext& context, bool enabled,
                                                                const std::function<CameraLidarRefineRequest()>& request) {
  Action action = fresh_ ? Action::OverlayChanged : Action::None;  // a result came in: show it
  fresh_ = false;
  section_title(ICON_FLASK, "Targetless check (no board)");
  if (job_id_ != 0) {
    for (const JobInfo& j : context.jobs.snapshot())
      if (j.id == job_id_) {
        ImGui::ProgressBar(static_cast<float>(j.progress), ImVec2(-1, 0), j.stage.c_str());
        break;
      }
    if (ImGui::Button(CAL_ICON_STOP " Cancel##refine")) context.jobs.cancel(job_id_);
  } else {
    ImGui::BeginDisabled(!enabled);
    if (ImGui::Button(ICON_FLASK " Check / refine extrinsic")) start(context, request());
    ImGui::EndDisabled();
    item_tooltip("Without a board, on ordinary scenes: do the LiDAR's range edges (posts, trunks, box and wall sides) fall on "
                 "image edges? Says whether camera_from_lidar (with the nudge) is still right and refines it within 5 deg and "
                 "15 cm. Uses up to 8 of the pairs. Same as `furrow refine lidar`.");
  }
  if (!error_.empty() && error_ != "cancelled") ImGui::TextColored(ImVec4(0.95f, 0.45f, 0.4f, 1), "%s  %s", ICON_TIMES, error_.c_str());
  if (!result_) return action;
  const calib::LidarRefineResult& r = *result_;
  const bool right = r.verdict == calib::RefineVerdict::StillRight, drifted = r.verdict == calib::RefineVerdict::Drifted;
  const ImVec4 colour = right ? ImVec4(0.45f, 0.8f, 0.35f, 1) : drifted ? ImVec4(0.95f, 0.6f, 0.25f, 1) : ImVec4(0.7f, 0.7f, 0.7f, 1);
  ImGui::TextColored(colour, "%s  %s", right ? ICON_CHECK : ICON_WARNING,
                     right ? "still right" : drifted ? "drifted" : "not enough structure");
  ImGui::TextWrapped("%s", r.reason.c_str());
  mono_text("score  %.3f -> %.3f", r.score_given, r.score_refined);
  item_tooltip("Edge-weighted share of the LiDAR edge points that land on image edges (1 = all), before and after");
  mono_text("change %.3f deg, %.1f mm", r.rotation_change_deg, r.translation_change_m * 1000);
  if (r.verdict != calib::RefineVerdict::Insufficient) {
    int show = show_refined_ ? 1 : 0;
    ImGui::TextUnformatted("overlay");
    ImGui::SameLine();
    if (ImGui::RadioButton("before", &show, 0)) action = Action::OverlayChanged;
    ImGui::SameLine();
    if (ImGui::RadioButton("after", &show, 1)) action = Action::OverlayChanged;
    show_refined_ = show == 1;
    ImGui::SameLine();
    if (ImGui::Button("Use refined")) action = Action::UseRefined;
    item_tooltip("Make the refined camera_from_lidar the panel's (the nudge is cleared); then save it");
  }
  return action;
}

}  // namespace furrow::app
