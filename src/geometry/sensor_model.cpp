#include "seamtrack/geometry/sensor_model.hpp"

namespace seamtrack::geometry {

SensorModel::SensorModel(const Camera& camera, const LaserPlane& plane, const Pose& e_T_c)
    : camera_(camera), plane_(plane), e_T_c_(e_T_c) {}

RayHit SensorModel::pixel_to_camera(const Vec2& pixel) const noexcept {
  const auto n = camera_.normalize(pixel);
  if (!n) return RayHit{Vec3::Zero(), RayStatus::outside_lens_model};
  return intersect_ray(plane_, *n);
}

RayHit SensorModel::pixel_to_end_effector(const Vec2& pixel) const noexcept {
  RayHit hit = pixel_to_camera(pixel);
  if (hit) hit.point = e_T_c_ * hit.point;  // (34)
  return hit;
}

RayHit SensorModel::pixel_to_world(const Vec2& pixel, const Pose& w_T_e) const noexcept {
  RayHit hit = pixel_to_end_effector(pixel);
  if (hit) hit.point = w_T_e * hit.point;  // (7)
  return hit;
}

std::optional<Vec2> SensorModel::camera_to_pixel(const Vec3& p) const noexcept { return camera_.project(p); }

std::optional<Vec2> SensorModel::end_effector_to_pixel(const Vec3& p) const noexcept {
  return camera_.project(e_T_c_.inverse() * p);
}

}  // namespace seamtrack::geometry
