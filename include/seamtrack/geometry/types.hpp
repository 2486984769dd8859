// Fixed-size Eigen types used across stages (no heap allocation).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace seamtrack::geometry {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat32 = Eigen::Matrix<double, 3, 2>;
using Mat23 = Eigen::Matrix<double, 2, 3>;
// A rigid transform aTb: maps coordinates in frame b to frame a (mm).
using Pose = Eigen::Isometry3d;

}  // namespace seamtrack::geometry
