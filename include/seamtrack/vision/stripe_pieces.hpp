// A stripe in two pieces, for the butt and lap locators: the break between them (a
// butt joint's gap, a lap's unseen step face) and each piece's line and end.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "seamtrack/geometry/types.hpp"
#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/line_fit.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

// The widest hole (at least min_gap_px) between consecutive measured points, or the
// largest jump of at least min_jump_px across one (kHolesOnly: none); both pieces at
// least min_segment_points long. The left piece ends at index left_end, the right one
// starts at right_start.
inline constexpr double kHolesOnly = std::numeric_limits<double>::infinity();
bool find_break(const Polyline& measured, const FeatureSettings& config, double min_jump_px, int& left_end,
                int& right_start) noexcept;

// Where the stripe on `line` ends, from its point `from` going dir (+1: towards +u):
// column by column (row by row on a steep line), where the brightness across the line
// (within 2 px, on the current frame) falls to half the piece's typical peak.
geometry::Vec2 piece_end(const common::ImageView& frame, const Line2& line, const geometry::Vec2& from, int dir,
                         double background) noexcept;

struct StripePieces {
  Line2 lines[2];  // left, right piece (image)
  // Where the left piece ends and the right one starts: image, camera frame.
  geometry::Vec2 ends[2] = {geometry::Vec2::Zero(), geometry::Vec2::Zero()};
  geometry::Vec3 ends_xyz[2] = {geometry::Vec3::Zero(), geometry::Vec3::Zero()};
  double confidence = 0;    // from the fits' residuals
  int split[2] = {-1, -1};  // the break's indices in the measured centres: left piece's last, right piece's first
};

class PieceFitter {
public:
  PieceFitter(const FeatureSettings& config, int width);  // allocates

  // Fits the pieces [.., left_end] and [right_start, ..] of the measured centres near
  // the split (a piece may bend further away). Across a break the ends are where each
  // piece's brightness along its line falls to half; with step_only (a step without a
  // break) the pieces' last points. Sets out.main_line to the piece with more inliers.
  // False with no_features when a piece cannot be fitted or an end does not triangulate.
  bool fit(const LocatorInput& in, int left_end, int right_start, bool step_only, StripePieces& pieces,
           FrameResult& out) noexcept;

private:
  FeatureSettings cfg_;
  std::vector<std::uint8_t> inliers_;  // RANSAC's
};

}  // namespace seamtrack::vision
