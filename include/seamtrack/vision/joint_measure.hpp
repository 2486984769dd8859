// The joint's measurements in the laser plane, mm, into FrameResult: gap_mm,
// width_mm, mismatch_mm, area_mm2 (docs/vision.md "Measurements"). Unset values stay NaN.
#pragma once

#include "seamtrack/geometry/sensor_model.hpp"
#include "seamtrack/vision/centre_line.hpp"
#include "seamtrack/vision/line_fit.hpp"
#include "seamtrack/vision/result.hpp"

namespace seamtrack::vision {

// A plate's surface line in the laser plane (camera frame, mm): a point on it, its
// direction (towards +u in the image) and its normal in the plane, towards the camera.
struct PlateFrame {
  geometry::Vec3 origin = geometry::Vec3::Zero();
  geometry::Vec3 along = geometry::Vec3::UnitX();
  geometry::Vec3 up = geometry::Vec3::UnitY();
  // Height above the plate's line (negative: below it, away from the camera).
  double height(const geometry::Vec3& p) const noexcept { return up.dot(p - origin); }
};
// False when the image line's points miss the laser plane.
bool plate_frame(const geometry::SensorModel& sensor, const Line2& plate, PlateFrame& out) noexcept;

// A groove's outline in the image: the top edges, and where the walls end at the root
// (the two ends of the root opening; both the same point when the walls meet).
struct GrooveOutline {
  geometry::Vec2 left_edge, root_left, root_right, right_edge;
};

// A groove: gap = the root opening and width = the top width, both along left_plate's
// 3-D line; mismatch = the right edge's depth below that line (signed: + lower);
// area between the line joining the top edges and the profile (the measured centres,
// the root ends and the opening bridged straight).
void measure_groove(const geometry::SensorModel& sensor, const GrooveOutline& groove, const Line2& left_plate,
                    const Polyline& measured, FrameResult& out) noexcept;

// A gap between `left` and `right` (butt): gap, mismatch and area as a groove's whose
// walls end at its top edges; no top width.
void measure_groove(const geometry::SensorModel& sensor, const geometry::Vec2& left, const geometry::Vec2& right,
                    const Line2& left_plate, const Polyline& measured, FrameResult& out) noexcept;

// A fillet's gap: the web's end's distance from the flange's 3-D line.
void measure_fillet_gap(const geometry::SensorModel& sensor, const geometry::Vec2& web_end, const Line2& flange,
                        FrameResult& out) noexcept;

// A step (lap): mismatch = the root's distance from the upper plate's 3-D line (the
// step height, positive whichever side the upper plate is on); no gap, no area.
void measure_step(const geometry::SensorModel& sensor, const geometry::Vec2& root, const Line2& upper_plate,
                  FrameResult& out) noexcept;

}  // namespace seamtrack::vision
