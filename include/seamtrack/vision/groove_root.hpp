// Where a groove's walls end at its root, for the V-groove and bevel locators. The
// walls' lines meet at their intersection (the apex) only when the root is closed;
// with a root opening, a root face seen or a high-low step, the stripe leaves each
// wall before it. A wall's end: walking its fitted line from the wall towards the
// apex, the point where the current frame's brightness on the line falls to half its
// level on the wall.
#pragma once

#include <optional>

#include "seamtrack/common/image.hpp"
#include "seamtrack/geometry/sensor_model.hpp"
#include "seamtrack/geometry/types.hpp"
#include "seamtrack/vision/centre_line.hpp"
#include "seamtrack/vision/corner_candidates.hpp"
#include "seamtrack/vision/joint_measure.hpp"
#include "seamtrack/vision/line_fit.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

inline constexpr double kRadPerDegree = 3.14159265358979323846 / 180;

// An end less than this short of the apex (px along the wall) counts as the apex:
// the walls meet.
inline constexpr double kWallsMeetPx = 1.0;
// The walls' root is on the stripe when a measured centre lies this close to it (px):
// a blurred V's corner is cut by a few px; a rounded root (U) leaves the walls' lines
// tens of px before they meet.
inline constexpr double kRootReachPx = 8.0;

// The last measured centre on `line` (within tol_px) walking from u_from towards
// u_to, before the centres leave it (kOffLinePoints in a row off it); its foot on the
// line. nullopt when none is on it.
std::optional<geometry::Vec2> last_on_line(const Polyline& measured, const Line2& line, double u_from, double u_to,
                                           double tol_px) noexcept;

// Consecutive centres further apart along u than this have a hole between them.
inline constexpr double kMaxStepPx = 2.0;

// Whether the stripe breaks between measured centres k-1 and k: a hole (more than
// kMaxStepPx columns), or a jump in v this much (px) beyond its neighbours' steps (a
// high-low step seen edge-on; a steep wall's centres are far apart too).
inline constexpr double kJumpPx = 3.0;
bool breaks_at(const Polyline& measured, std::size_t k) noexcept;

// Whether the stripe breaks (breaks_at) near or between u0 and u1.
bool hole_between(const Polyline& measured, double u0, double u1) noexcept;

// Walking `line` from `from` (on the wall, in the stripe) towards `to`, at most
// `beyond` px past it: where the brightness on the line (a 3 px band across it, above
// `background`) falls to half the wall's (its median 4-20 px behind `from`, on the
// wall: wall_from is its other end). When
// `from` is already dim (past the fall), walking back from it towards wall_from.
// nullopt when it does not fall there, or the wall is not lit.
std::optional<geometry::Vec2> stripe_end_on_line(const common::ImageView& f, const Line2& line,
                                                 const geometry::Vec2& wall_from, const geometry::Vec2& from,
                                                 const geometry::Vec2& to, double beyond, double background) noexcept;

// How far `p` lies short of `apex` walking along `line` from wall_from (px; negative past it).
double short_of(const Line2& line, const geometry::Vec2& wall_from, const geometry::Vec2& apex,
                const geometry::Vec2& p) noexcept;

// Root openings are 0-3 mm and high-low up to 2 mm (the joint catalogue): wider, or
// plates further apart (a raised block's top and the plate), is not a groove.
inline constexpr double kMaxRootOpeningMm = 3.5;
inline constexpr double kMaxMismatchMm = 2.5;
// False (and the measurements reset to NaN) when out.gap_mm exceeds kMaxRootOpeningMm
// or |out.mismatch_mm| kMaxMismatchMm.
bool plausible_measures(FrameResult& out) noexcept;

// The root candidate: a turning point on the groove side at least half as deep as the
// deepest, the deepest (nearest features.desired_uv when set, §6.3); -1 when none.
int pick_root(const FeatureSettings& config, const CornerCandidates& cs) noexcept;

// A groove's 3-D shape in the laser plane against the plausible range of its family.
// Depth: of the seam point below the line joining the top edges (away from the
// camera); wall angle: each wall, from its top edge to its root end, against that line.
struct GrooveLimits {
  double min_depth_mm, max_depth_mm;
  double min_wall_rad, max_wall_rad;
};
enum class GrooveFault {
  none,
  not_below,  // the root is not below its edges: a ridge, a raised block or a flat plate
  too_deep,
  wall_angle,  // a wall flat, overhanging or rising towards the root
};
GrooveFault check_groove(const geometry::SensorModel& sensor, const GrooveOutline& groove, const geometry::Vec2& seam,
                         const GrooveLimits& limits) noexcept;

}  // namespace seamtrack::vision
