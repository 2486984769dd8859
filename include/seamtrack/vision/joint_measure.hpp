// The joint's measurements in the laser plane, mm, into FrameResult: gap_mm,
// mismatch_mm, area_mm2 (docs/vision.md "Measurements"). Unset values stay NaN.
#pragma once

#include "seamtrack/geometry/sensor_model.hpp"
#include "seamtrack/vision/centre_line.hpp"
#include "seamtrack/vision/line_fit.hpp"
#include "seamtrack/vision/result.hpp"

namespace seamtrack::vision {

// A groove or gap between `left` and `right` (image): their 3-D distance, the right
// point's distance from left_plate's 3-D line, and the area between the measured
// profile and the straight line joining them.
void measure_groove(const geometry::SensorModel& sensor, const geometry::Vec2& left, const geometry::Vec2& right,
                    const Line2& left_plate, const Polyline& measured, FrameResult& out) noexcept;

// A step (lap): mismatch = the root's distance from the upper plate's 3-D line (the
// step height, positive whichever side the upper plate is on); no gap, no area.
void measure_step(const geometry::SensorModel& sensor, const geometry::Vec2& root, const Line2& upper_plate,
                  FrameResult& out) noexcept;

}  // namespace seamtrack::vision
