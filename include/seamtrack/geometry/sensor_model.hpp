// The structured-light sensor: camera + laser plane + hand-eye transform eTc.
// Pixel -> camera (5)-(6) -> end-effector (34) -> world (7), and back.
#pragma once

#include <optional>

#include "seamtrack/geometry/camera.hpp"
#include "seamtrack/geometry/laser_plane.hpp"
#include "seamtrack/geometry/types.hpp"

namespace seamtrack::geometry {

class SensorModel {
public:
  SensorModel() = default;
  SensorModel(const Camera& camera, const LaserPlane& plane, const Pose& e_T_c);

  const Camera& camera() const noexcept { return camera_; }
  const LaserPlane& plane() const noexcept { return plane_; }
  const Pose& e_T_c() const noexcept { return e_T_c_; }

  RayHit pixel_to_camera(const Vec2& pixel) const noexcept;
  RayHit pixel_to_end_effector(const Vec2& pixel) const noexcept;
  RayHit pixel_to_world(const Vec2& pixel, const Pose& w_T_e) const noexcept;

  std::optional<Vec2> camera_to_pixel(const Vec3& p_camera) const noexcept;
  std::optional<Vec2> end_effector_to_pixel(const Vec3& p_ee) const noexcept;

private:
  Camera camera_{};
  LaserPlane plane_{};
  Pose e_T_c_ = Pose::Identity();
};

}  // namespace seamtrack::geometry
