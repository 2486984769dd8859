// Differential relations between the image and Cartesian space (36)-(38).
//
// Distortion: J is defined on ideal (undistorted) pixel coordinates, as in the
// chapter. For a distorted camera, pass Camera::undistort_pixel() of the feature.
#pragma once

#include "seamtrack/geometry/sensor_model.hpp"

namespace seamtrack::geometry {

// J_c(u, v) of (36): d[x_c y_c z_c] = J_c d[u v].
Mat32 image_to_camera_jacobian(const Intrinsics& k, const LaserPlane& plane, const Vec2& ideal_pixel) noexcept;

// J(u, v) = eR_c J_c(u, v) of (38), in the end-effector frame.
Mat32 image_to_end_effector_jacobian(const SensorModel& sensor, const Vec2& ideal_pixel) noexcept;

// The linearised camera model d[u v] / d p_e at an end-effector-frame point: the
// M_in eM_c^-1 block of (46), without distortion.
Mat23 end_effector_to_image_jacobian(const SensorModel& sensor, const Vec3& p_ee) noexcept;

}  // namespace seamtrack::geometry
