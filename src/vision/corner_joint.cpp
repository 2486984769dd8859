#include "seamtrack/vision/corner_joint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace seamtrack::vision {

using geometry::Vec2;

namespace {
constexpr double kSideReachArms = 10;    // the chord's ends: this many second-difference arms along each side
constexpr double kMinPlateShare = 0.5;   // a plate's line: at least this share of two_line_score's window in centres
constexpr double kMaxReachPlates = 3.0;  // the farther plate's centres: within this many of those lengths of the corner
}  // namespace

double plate_reach(const Polyline& measured, const Line2* lines, int s, const Vec2& corner, double tol, Vec2& tip,
                   double* extent) noexcept {
  double best = std::numeric_limits<double>::infinity(), far = 0;
  tip = corner;
  for (std::size_t i = 0; i < measured.size; ++i) {
    const Vec2 q(measured.u[i], measured.v[i]);
    const double side = (s == 0 ? -1.0 : 1.0) * lines[s].dir.dot(q - corner);
    if (side <= 0 || std::abs(lines[s].distance(q)) > tol || std::abs(lines[1 - s].distance(q)) <= tol) continue;
    const double d = (q - corner).norm();
    if (d < best) best = d, tip = q;
    far = std::max(far, d);
  }
  if (extent) *extent = std::isfinite(best) ? far - best : 0;
  return best;
}

CornerJoint::CornerJoint(const FeatureSettings& config, int width)
    : cfg_(config), refiner_(config, width), surfaces_(config, width) {}

double CornerJoint::depth(const LocatorInput& in, const Vec2& c, const Line2& left, const Line2& right) const noexcept {
  const double reach = kSideReachArms * cfg_.d2_step_px;
  const Vec2 a = left.foot(c) - left.dir * reach, b = right.foot(c) + right.dir * reach;
  Line2 chord;
  chord.point = a;
  chord.dir = (b - a).normalized();
  return far_side(in.sensor, chord) * chord.distance(c);
}

bool CornerJoint::locate(const LocatorInput& in, const CornerFamily& family, Corner& corner, Line2* lines,
                         FrameResult& out) noexcept {
  const CornerCandidates& cs = in.candidates;
  if (cs.count == 0) return no_features(out, "no turning point in the stripe");
  const double sign = family.bend == Bend::concave ? 1.0 : -1.0;
  int pick = -1;
  double best = 1e300;
  Line2 sides[2];
  for (std::size_t i = 0; i < cs.count; ++i) {
    const CornerCandidate& cd = cs.items[i];
    const double fit = two_line_score(cfg_, in.measured, cd.uv.x(), sides);
    if (fit < kMinTwoLineScore || sign * depth(in, cd.uv, sides[0], sides[1]) <= 0) continue;
    const double key = cfg_.desired_uv ? distance_to_desired(cfg_, cd.uv) : -fit;
    if (key < best) best = key, pick = static_cast<int>(i);
  }
  if (pick < 0) return no_features(out, family.no_corner);
  const CornerCandidate& rc = cs.items[static_cast<std::size_t>(pick)];
  corner = Corner{};
  corner.u = rc.uv.x(), corner.uv = rc.uv;
  if (!refiner_.refine(in.measured, &corner, 1, lines)) return no_features(out, "a plate is too short to fit");
  if (sign * depth(in, corner.uv, lines[0], lines[1]) <= 0) return no_features(out, family.wrong_bend);
  // Plates, not a spatter streak or a glint: each side's centres on its line span half a
  // window (px along the line: a steep plate has few columns); one plate reaches the
  // corner, the other within a window and a half (a curved member leaves its line before
  // the corner).
  const double plate = kMinPlateShare * kCornerWindowArms * cfg_.d2_step_px;
  const double tol = kPlateCentreInliers * cfg_.ransac_inlier_px;
  Vec2 tip;
  double e0 = 0, e1 = 0;
  const double r0 = plate_reach(in.measured, lines, 0, corner.uv, tol, tip, &e0),
               r1 = plate_reach(in.measured, lines, 1, corner.uv, tol, tip, &e1);
  if (e0 < plate || e1 < plate) return no_features(out, "the corner's plates are too short (a streak or a glint)");
  if (std::min(r0, r1) > plate || std::max(r0, r1) > kMaxReachPlates * plate)
    return no_features(out, "the corner lies off the stripe (a plate ends far from it)");
  // The included angle in 3-D, between the plates' directions away from the corner.
  const double reach = kSideReachArms * cfg_.d2_step_px;
  const auto c = in.sensor.pixel_to_camera(corner.uv), a = in.sensor.pixel_to_camera(corner.uv - lines[0].dir * reach),
             b = in.sensor.pixel_to_camera(corner.uv + lines[1].dir * reach);
  if (!c || !a || !b) return no_features(out, "the corner's plates do not triangulate");
  const double angle =
      std::acos(std::clamp((a.point - c.point).normalized().dot((b.point - c.point).normalized()), -1.0, 1.0));
  if (angle < family.min_angle || angle > family.max_angle) return no_features(out, family.bad_angle);
  const double skip = 2.0 * (cfg_.corner_exclusion_px + cfg_.d2_step_px);
  if (surfaces_.parallel_beyond(in.measured, lines[1], lines[0], corner.uv.x() + skip, +1) ||
      surfaces_.parallel_beyond(in.measured, lines[0], lines[1], corner.uv.x() - skip, -1))
    return no_features(out, family.block);
  return true;
}

}  // namespace seamtrack::vision
