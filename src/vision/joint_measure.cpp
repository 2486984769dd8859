#include "seamtrack/vision/joint_measure.hpp"

namespace seamtrack::vision {

using geometry::Vec3;

namespace {

// Distance of p from the 3-D line of the image line `plate`, or NaN.
double distance_from_plate(const geometry::SensorModel& sensor, const Line2& plate, const Vec3& p) noexcept {
  const auto p0 = sensor.pixel_to_camera(plate.at(-50)), p1 = sensor.pixel_to_camera(plate.at(50));
  if (!p0 || !p1) return kNaN;
  const Vec3 d = (p1.point - p0.point).normalized();
  const Vec3 w = p - p0.point;
  return (w - d * d.dot(w)).norm();
}

}  // namespace

void measure_groove(const geometry::SensorModel& sensor, const geometry::Vec2& left, const geometry::Vec2& right,
                    const Line2& left_plate, const Polyline& measured, FrameResult& out) noexcept {
  out.gap_mm = out.mismatch_mm = out.area_mm2 = kNaN;
  const auto a = sensor.pixel_to_camera(left), b = sensor.pixel_to_camera(right);
  if (!a || !b) return;
  out.gap_mm = (b.point - a.point).norm();
  out.mismatch_mm = distance_from_plate(sensor, left_plate, b.point);
  // Area between the profile and the straight line joining the edges (shoelace in 3-D).
  Vec3 acc = Vec3::Zero();
  Vec3 prev = a.point;
  for (std::size_t i = 0; i < measured.size; ++i) {
    if (measured.u[i] <= left.x() || measured.u[i] >= right.x()) continue;
    const auto h = sensor.pixel_to_camera({measured.u[i], measured.v[i]});
    if (!h) continue;
    acc += prev.cross(h.point);
    prev = h.point;
  }
  acc += prev.cross(b.point) + b.point.cross(a.point);
  out.area_mm2 = 0.5 * acc.norm();
}

void measure_step(const geometry::SensorModel& sensor, const geometry::Vec2& root, const Line2& upper_plate,
                  FrameResult& out) noexcept {
  out.gap_mm = out.mismatch_mm = out.area_mm2 = kNaN;
  if (const auto r = sensor.pixel_to_camera(root)) out.mismatch_mm = distance_from_plate(sensor, upper_plate, r.point);
}

}  // namespace seamtrack::vision
