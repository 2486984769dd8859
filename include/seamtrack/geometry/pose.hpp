// Building and checking rigid transforms.
#pragma once

#include <optional>
#include <string>

#include "seamtrack/geometry/types.hpp"

namespace seamtrack::geometry {

struct RotationCheck {
  double orthonormality_error = 0;  // max |R^T R - I| element
  double determinant = 0;
};

RotationCheck check_rotation(const Mat3& r) noexcept;

// The rotation nearest to r in the Frobenius norm (SVD, det = +1).
Mat3 nearest_rotation(const Mat3& r) noexcept;

// Pose from a rotation and a translation.
Pose make_pose(const Mat3& r, const Vec3& t) noexcept;

// Pose from position (mm) and roll-pitch-yaw (rad, fixed axes X then Y then Z,
// R = Rz(yaw) Ry(pitch) Rx(roll)), the Yaskawa Rx Ry Rz convention.
Pose pose_from_xyz_rpy(const Vec3& xyz, const Vec3& rpy) noexcept;
Vec3 rpy_from_rotation(const Mat3& r) noexcept;

}  // namespace seamtrack::geometry
