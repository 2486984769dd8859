// A joint that is one corner between two straight plates: concave (fillet / T-joint,
// the root) or convex (outside corner, the apex). The corner is the turning point best
// explained by two straight plates (two_line_score at least kMinTwoLineScore; nearest
// desired_uv when set) that bends the right way, refined to the plates' intersection.
// Refused: the wrong bend, an included angle outside the family's range, a stripe that
// turns back parallel to one plate beyond the other (a raised block's corner), plates
// shorter than half a window or ending far from the corner (a spatter streak, a
// reflection: the corner off the stripe).
#pragma once

#include <numbers>

#include "seamtrack/vision/corner_fit.hpp"
#include "seamtrack/vision/joint_checks.hpp"
#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

inline constexpr double kDegree = std::numbers::pi / 180;

enum class Bend { concave, convex };  // seen from the camera: a valley, a ridge

struct CornerFamily {
  Bend bend;
  double min_angle, max_angle;  // included angle between the plates in 3-D, rad
  // Reasons (literals) for the refusals.
  const char* no_corner;
  const char* wrong_bend;
  const char* bad_angle;
  const char* block;
};

// A plate's centre: within this many inlier widths of its line.
inline constexpr double kPlateCentreInliers = 2.0;

// The centre of plate s (lines[s], 0 the left one) nearest the corner: within tol of its
// line, beyond tol of the other's, on its side of the corner. Its distance from the
// corner (infinity when there is none), the centre in tip; extent, when given, receives
// how far such centres run on beyond it, px.
double plate_reach(const Polyline& measured, const Line2* lines, int s, const geometry::Vec2& corner, double tol,
                   geometry::Vec2& tip, double* extent = nullptr) noexcept;

class CornerJoint {
public:
  CornerJoint(const FeatureSettings& config, int width);  // allocates

  // The refined corner and its two plates' lines (left, right); false with no_features.
  bool locate(const LocatorInput& in, const CornerFamily& family, Corner& corner, Line2* lines,
              FrameResult& out) noexcept;

private:
  // Signed: > 0 when the corner lies beyond the chord between its sides (a valley).
  double depth(const LocatorInput& in, const geometry::Vec2& c, const Line2& left, const Line2& right) const noexcept;

  FeatureSettings cfg_;
  CornerRefiner refiner_;
  SurfaceCheck surfaces_;
};

}  // namespace seamtrack::vision
