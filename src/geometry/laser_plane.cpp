#include "seamtrack/geometry/laser_plane.hpp"

#include <cmath>

namespace seamtrack::geometry {

double LaserPlane::distance() const noexcept { return 1.0 / normal().norm(); }

double LaserPlane::signed_distance(const Vec3& p) const noexcept { return residual(p) / normal().norm(); }

std::string_view to_string(RayStatus s) noexcept {
  switch (s) {
    case RayStatus::ok: return "ok";
    case RayStatus::parallel_to_plane: return "camera ray parallel to the laser plane";
    case RayStatus::behind_camera: return "laser plane meets the ray behind the camera";
    case RayStatus::outside_lens_model: return "pixel outside the lens distortion model";
  }
  return "unknown";
}

RayHit intersect_ray(const LaserPlane& plane, const Vec2& n, double eps) noexcept {
  // (6): t = -1 / (a x_c1 + b y_c1 + c), point = t [x_c1, y_c1, 1].
  const double d = plane.a * n.x() + plane.b * n.y() + plane.c;
  RayHit hit;
  if (!std::isfinite(d) || std::abs(d) < eps) {
    hit.status = RayStatus::parallel_to_plane;
    return hit;
  }
  const double t = -1.0 / d;
  hit.point = Vec3(n.x() * t, n.y() * t, t);
  if (t <= 0) hit.status = RayStatus::behind_camera;
  return hit;
}

}  // namespace seamtrack::geometry
