// The checks every calibration import passes before Furrow uses or exports it: what a robot would
// trip on if it loaded the file (a negative focal length, a principal point far outside the image,
// a reflected rotation, NaN anywhere).
#pragma once
#include <string>

#include "core/io/calibration_file.h"

namespace furrow::io {

// Tolerances, stated once (docs/calibration.md, "Import checks").
inline constexpr double kPrincipalPointMargin = 0.10;  // cx in [-10 %, 110 %] of the width (cy: height)
inline constexpr int kMaxImageSidePx = 65536;
inline constexpr double kRotationTolerance = 1e-3;     // max |(R^T R - I)_ij| and |det R - 1|

// Throws furrow::Error("'<source>': <camera> <value> ...") at the first violated rule:
// finite K, distortion, rotations, translations, projections and Q; fx, fy > 0; 1 <= width, height
// <= kMaxImageSidePx; principal point inside the image with the margin above; every rotation
// (stereo R, R1, R2, each camera's rectification) orthonormal with det +1; stereo |T| > 0;
// rectified projections with positive focal lengths.
void check_calibration(const CalibrationRecord& record, const std::string& source);

// Throws furrow::Error("'<source>': <what> is not a rotation ...") unless R is finite and
// orthonormal with det +1 within kRotationTolerance. Extrinsic imports use it too.
void require_rotation(const cv::Matx33d& R, const std::string& what, const std::string& source);

}  // namespace furrow::io
