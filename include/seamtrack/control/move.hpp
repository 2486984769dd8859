// A relative Cartesian move of the end-effector, expressed in the end-effector
// frame at the time it is commanded: translation in mm, rotation as a rotation
// vector in rad.
#pragma once

#include "seamtrack/geometry/types.hpp"

namespace seamtrack::control {

struct Move {
  geometry::Vec3 translation = geometry::Vec3::Zero();
  geometry::Vec3 rotation = geometry::Vec3::Zero();

  bool finite() const noexcept { return translation.allFinite() && rotation.allFinite(); }
  // eOld_T_eNew: where the end-effector frame is after the move, in the frame before it.
  geometry::Pose as_pose() const noexcept;
};

}  // namespace seamtrack::control
