#include "seamtrack/vision/joint_measure.hpp"

#include <cmath>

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

bool plate_frame(const geometry::SensorModel& sensor, const Line2& plate, PlateFrame& out) noexcept {
  // Far enough apart that centre noise does not tilt the 3-D line.
  constexpr double kHalfSpanPx = 50;
  const auto p0 = sensor.pixel_to_camera(plate.at(-kHalfSpanPx)), p1 = sensor.pixel_to_camera(plate.at(kHalfSpanPx));
  if (!p0 || !p1) return false;
  out.origin = p0.point;
  out.along = (p1.point - p0.point).normalized();
  out.up = sensor.plane().normal().normalized().cross(out.along);
  if (out.up.dot(-out.origin) < 0) out.up = -out.up;  // the camera is at the origin
  return true;
}

void measure_groove(const geometry::SensorModel& sensor, const GrooveOutline& groove, const Line2& left_plate,
                    const Polyline& measured, FrameResult& out) noexcept {
  out.gap_mm = out.width_mm = out.mismatch_mm = out.area_mm2 = kNaN;
  PlateFrame plate;
  const auto le = sensor.pixel_to_camera(groove.left_edge), rl = sensor.pixel_to_camera(groove.root_left),
             rr = sensor.pixel_to_camera(groove.root_right), re = sensor.pixel_to_camera(groove.right_edge);
  if (!le || !rl || !rr || !re || !plate_frame(sensor, left_plate, plate)) return;
  out.gap_mm = plate.along.dot(rr.point - rl.point);
  out.width_mm = plate.along.dot(re.point - le.point);
  out.mismatch_mm = -plate.height(re.point);
  // Area: shoelace in 3-D over left edge, the profile down to the left root end, across
  // the opening, the profile up from the right root end, the right edge.
  Vec3 acc = Vec3::Zero();
  Vec3 prev = le.point;
  auto add = [&](const Vec3& p) {
    acc += prev.cross(p);
    prev = p;
  };
  auto add_profile = [&](double u0, double u1) {
    for (std::size_t i = 0; i < measured.size; ++i) {
      if (measured.u[i] <= u0 || measured.u[i] >= u1) continue;
      if (const auto h = sensor.pixel_to_camera({measured.u[i], measured.v[i]})) add(h.point);
    }
  };
  add_profile(groove.left_edge.x(), groove.root_left.x());
  add(rl.point);
  add(rr.point);
  add_profile(groove.root_right.x(), groove.right_edge.x());
  add(re.point);
  add(le.point);
  out.area_mm2 = 0.5 * std::abs(acc.dot(sensor.plane().normal().normalized()));
}

void measure_groove(const geometry::SensorModel& sensor, const geometry::Vec2& left, const geometry::Vec2& right,
                    const Line2& left_plate, const Polyline& measured, FrameResult& out) noexcept {
  // The profile inside the gap (a lit backing) counts in the area; the gap is the edges' distance.
  measure_groove(sensor, {left, right, right, right}, left_plate, measured, out);
  out.gap_mm = out.width_mm;
  out.width_mm = kNaN;
}

void measure_fillet_gap(const geometry::SensorModel& sensor, const geometry::Vec2& web_end, const Line2& flange,
                        FrameResult& out) noexcept {
  out.gap_mm = kNaN;
  if (const auto e = sensor.pixel_to_camera(web_end)) out.gap_mm = distance_from_plate(sensor, flange, e.point);
}

void measure_step(const geometry::SensorModel& sensor, const geometry::Vec2& root, const Line2& upper_plate,
                  FrameResult& out) noexcept {
  out.gap_mm = out.mismatch_mm = out.area_mm2 = kNaN;
  if (const auto r = sensor.pixel_to_camera(root)) out.mismatch_mm = distance_from_plate(sensor, upper_plate, r.point);
}

}  // namespace seamtrack::vision
