// Geometric checks the butt, lap, fillet and outside-corner locators share: which side
// of an image line is farther from the camera, the next surface beyond a joint (a
// raised block has two steps back to one surface), how far a point is from the stripe.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "seamtrack/common/image.hpp"
#include "seamtrack/geometry/sensor_model.hpp"
#include "seamtrack/vision/centre_line.hpp"
#include "seamtrack/vision/line_fit.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

// Lines within this angle are one orientation of surface (a block's top and its plate).
inline constexpr double kParallelRad = 0.1;

// +1 when the +normal side of `line` is farther from the camera, -1 when nearer, 0 when
// the rays miss the laser plane.
int far_side(const geometry::SensorModel& sensor, const Line2& line) noexcept;

// Distance from p to the nearest measured centre, px (infinity without centres).
double distance_to_stripe(const Polyline& measured, const geometry::Vec2& p) noexcept;

// The share of the points every px along the segment a-b (skip px at each end left out)
// where the frame reaches `level` within 2 px across the segment (0 when none).
double lit_share(const common::ImageView& frame, const geometry::Vec2& a, const geometry::Vec2& b, double level,
                 double skip) noexcept;

class SurfaceCheck {
public:
  SurfaceCheck(const FeatureSettings& config, int width);  // allocates

  // The centres beyond u = from_u (dir +1: larger u) that are off `side` by more than
  // three inlier widths: their dominant straight line, when at least
  // max(min_segment_points, 10) centres fit it and it runs parallel to `other`.
  std::optional<Line2> parallel_beyond(const Polyline& measured, const Line2& side, const Line2& other, double from_u,
                                       int dir) noexcept;

  // Beyond from_u (where `side` ends, a step from `other`), an abrupt second step off
  // `side` of at least half the first (within the first's height along u: a hole or a
  // wall, not a gradual bend) to a surface parallel_beyond finds within
  // max(3 inlier widths, 0.3 of the step) of `other`'s line: the stripe steps back to
  // `other`'s surface, as over a raised block.
  bool returns_to(const Polyline& measured, const Line2& side, const Line2& other, double from_u, int dir) noexcept;

private:
  FeatureSettings cfg_;
  std::vector<double> u_, v_;
  std::vector<std::uint8_t> inliers_;
};

}  // namespace seamtrack::vision
