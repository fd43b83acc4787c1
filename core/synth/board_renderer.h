// Renders a chessboard as one camera sees it: each pixel's ray (through the lens distortion)
// is intersected with the board plane; pixels that an edge crosses are supersampled.
// Ground truth comes with the picture: the exact projections of the inner corners.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera/pose.h"
#include "core/synth/chessboard.h"
#include "core/synth/imaging.h"
#include "core/synth/ray_map.h"

namespace furrow::synth {

// Linear radiance (CV_32F) of the board in front of the backdrop (`backdrop`: CV_32F, the
// camera's image size, from Backdrop::render). With no pose: backdrop only (a capture that
// missed the board). Parallel over rows; the result does not depend on the thread count.
cv::Mat render_board_radiance(const RayMap& rays, const Chessboard& board,
                              const std::optional<camera::Pose>& camera_from_board, const cv::Mat& backdrop,
                              int supersampling);

// Radiance plus the imaging chain: the 8-bit grey image a camera would store.
cv::Mat render_board_image(const RayMap& rays, const Chessboard& board,
                           const std::optional<camera::Pose>& camera_from_board, const cv::Mat& backdrop,
                           const ImagingOptions& imaging, std::uint64_t noise_seed);

// Exact pixel positions of the inner corners (OpenCV order). Corners behind the camera come
// back as NaN (only possible for deliberately bad poses).
std::vector<cv::Point2d> project_corners(const camera::Intrinsics& camera, const Chessboard& board,
                                         const camera::Pose& camera_from_board);

}  // namespace furrow::synth
