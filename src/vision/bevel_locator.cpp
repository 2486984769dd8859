#include "seamtrack/vision/bevel_locator.hpp"

#include <algorithm>
#include <cmath>

#include "seamtrack/vision/corner_fit.hpp"
#include "seamtrack/vision/groove_root.hpp"
#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/joint_measure.hpp"

namespace seamtrack::vision {

using geometry::Vec2;
using geometry::Vec3;

namespace {
// A single bevel's plate point: within this many RANSAC inlier widths of the plate line.
constexpr double kOnPlateInliers = 3.0;
// Plausible single bevels: 0.5-50 mm deep; the bevel 15-85 deg from the plate, the
// square face within 20 deg of the plate's normal (the wall angle limits cover both).
constexpr GrooveLimits kBevelLimits{0.5, 50.0, 15 * kRadPerDegree, 110 * kRadPerDegree};

const char* bevel_fault(GrooveFault f) noexcept {
  switch (f) {
    case GrooveFault::none: return "";
    case GrooveFault::not_below: return "bevel: the root is not below the plates' edges (a ridge or a flat plate)";
    case GrooveFault::too_deep: return "bevel: deeper than 50 mm below the plates' edges";
    case GrooveFault::wall_angle: return "bevel: a wall at an implausible angle to the plates";
  }
  return "";
}

}  // namespace

BevelLocator::BevelLocator(const VisionSettings& config, int width) : cfg_(config.features), inliers_(uz(width), 0) {}

bool BevelLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  const int root = pick_root(cfg_, in.candidates);
  if (root < 0) return no_features(out, "bevel: no turning point on the groove side");
  const char* why = "";
  if (read(in, in.candidates.items[uz(root)], out, why)) return true;
  return no_features(out, why);
}

// The square face: within one arm (d2_step_px) of the root, the consecutive pair of
// centres with the steepest rise (steeper than 2:1), out of the groove by at least half
// the root's depth. Edges: where the bevel leaves the plate on its side (the two lines'
// intersection), and the square plate's end at the jump.
bool BevelLocator::read(const LocatorInput& in, const CornerCandidate& rc, FrameResult& out,
                        const char*& why) noexcept {
  const double* u = in.measured.u.data();
  const double* v = in.measured.v.data();
  const std::size_t n = in.measured.size;
  const Line2& main = in.candidates.main_line;
  const double sign = in.candidates.groove_sign;
  const double excl = cfg_.corner_exclusion_px, reach = kCornerWindowArms * cfg_.d2_step_px;
  const double ru = rc.uv.x(), root_depth = rc.dev * sign;
  auto depth = [&](std::size_t i) { return sign * main.distance(Vec2(u[i], v[i])); };
  why = "bevel: no square face (a jump) beside the root";
  if (root_depth <= 0 || n < 2) return false;
  std::size_t wall = 0;  // index of the pair's second point
  double best = 0.5 * root_depth;
  for (std::size_t i = 1; i < n; ++i) {
    const double du = u[i] - u[i - 1], rise = std::abs(depth(i) - depth(i - 1));
    const double near_u = std::min(std::abs(u[i - 1] - ru), std::abs(u[i] - ru));
    if (near_u > cfg_.d2_step_px || rise < 2 * du) continue;
    const bool right_wall = u[i - 1] >= ru - excl;  // bottom at i-1, top at i
    const double d_bottom = depth(right_wall ? i - 1 : i), d_top = depth(right_wall ? i : i - 1);
    if (d_bottom - d_top >= best) best = d_bottom - d_top, wall = i;
  }
  if (wall == 0) return false;
  const bool right_wall = u[wall - 1] >= ru - excl;
  const double wu = 0.5 * (u[wall - 1] + u[wall]);
  const double dir = right_wall ? -1.0 : 1.0;  // from the wall towards the bevel
  // Points with dir * (u - from) in (lo, hi], as an index range (u is sorted).
  auto range = [&](double from, double lo, double hi, std::size_t& i0, std::size_t& i1) {
    const double a = dir > 0 ? from + lo : from - hi, b = dir > 0 ? from + hi : from - lo;
    i0 = static_cast<std::size_t>(std::upper_bound(u, u + n, a) - u);
    i1 = static_cast<std::size_t>(std::upper_bound(u, u + n, b) - u);
    return i1 > i0 && static_cast<int>(i1 - i0) >= cfg_.min_segment_points;
  };
  auto fit = [&](std::size_t i0, std::size_t i1) {
    return ransac_line({u + i0, i1 - i0}, {v + i0, i1 - i0}, cfg_.ransac_inlier_px, cfg_.ransac_iterations,
                       {inliers_.data(), i1 - i0});
  };
  std::size_t i0 = 0, i1 = 0;
  why = "bevel: a plate beside the square face is too short to fit";
  // The plate beyond the wall, and the plate on the bevel's side (RANSAC: mostly plate).
  if (!range(wu, -reach, 0.0, i0, i1)) return false;
  const auto top_plate = fit(i0, i1);
  if (!range(wu, excl, reach, i0, i1)) return false;
  const auto bevel_plate = fit(i0, i1);
  if (!top_plate || !bevel_plate) return false;
  // Walking from the root up the bevel: its first point back on the plate.
  const double on_plate = kOnPlateInliers * cfg_.ransac_inlier_px;
  double eu = -1;
  for (std::size_t k = i0; k < i1; ++k) {
    const std::size_t i = dir > 0 ? k : i1 - 1 - (k - i0);
    if (dir * (u[i] - ru) < excl) continue;
    if (std::abs(bevel_plate->distance(Vec2(u[i], v[i]))) <= on_plate) {
      eu = u[i];
      break;
    }
  }
  why = "bevel: no bevel between the root and its plate";
  if (eu < 0 || !range(ru, excl, dir * (eu - ru) - excl, i0, i1)) return false;
  const auto bevel = fit(i0, i1);
  if (!bevel) return false;
  const auto edge = intersect(*bevel_plate, *bevel, std::sin(0.03));
  // The edge lies between the bevel's first plate point (within an arm) and the root.
  if (!edge || dir * (edge->x() - ru) <= excl || dir * (edge->x() - eu) > cfg_.d2_step_px) return false;
  // The square plate's end: where its stripe ends walking towards the bevel.
  const Vec2 jump_top = on_line(*top_plate, u[right_wall ? wall : wall - 1]);
  const auto top_end = stripe_end_on_line(in.frame, *top_plate, on_line(*top_plate, jump_top.x() - dir * reach),
                                          jump_top, jump_top, cfg_.d2_step_px, in.background);
  const Vec2 top = top_end ? *top_end : on_line(*top_plate, wu);
  // The square face: the square plate's normal through its end; the bevel meets it at R.
  PlateFrame square;
  const auto t3 = in.sensor.pixel_to_camera(top), b0 = in.sensor.pixel_to_camera(on_line(*bevel, eu)),
             b1 = in.sensor.pixel_to_camera(on_line(*bevel, ru));
  why = "bevel: the square face or the bevel misses the laser plane";
  if (!t3 || !b0 || !b1 || !plate_frame(in.sensor, *top_plate, square)) return false;
  const Vec3 bd = b1.point - b0.point;
  const double bd_along = square.along.dot(bd);
  if (std::abs(bd_along) < 1e-9) return false;
  const Vec3 r3 = b0.point + bd * (square.along.dot(t3.point - b0.point) / bd_along);
  const auto root_px = in.sensor.camera_to_pixel(r3);
  if (!root_px) return false;
  why = "bevel: the root is less than half its depth below the square plate";
  if (sign * (main.distance(*root_px) - main.distance(top)) < 0.5 * root_depth) return false;
  // The bevel's end, short of the face when the root is open.
  Vec2 bevel_end = *root_px, face_end = *root_px, seam = *root_px;
  const auto from = last_on_line(in.measured, *bevel, eu - dir * excl, root_px->x(), 2 * cfg_.ransac_inlier_px);
  if (from) {
    const auto e = stripe_end_on_line(in.frame, *bevel, *edge, *from, *root_px, 2.0 * excl, in.background);
    if (e && short_of(*bevel, *edge, *root_px, *e) > kWallsMeetPx) {
      const auto e3 = in.sensor.pixel_to_camera(*e);
      if (!e3) return false;
      const Vec3 f3 = t3.point + square.up * square.up.dot(e3.point - t3.point);
      const auto f = in.sensor.camera_to_pixel(f3), m = in.sensor.camera_to_pixel(0.5 * (e3.point + f3));
      if (!f || !m) return false;
      bevel_end = *e, face_end = *f, seam = *m;
    }
  }
  const Vec2 left = right_wall ? *edge : top, right = right_wall ? top : *edge;
  const GrooveOutline outline{left, right_wall ? bevel_end : face_end, right_wall ? face_end : bevel_end, right};
  const GrooveFault fault = check_groove(in.sensor, outline, seam, kBevelLimits);
  if (fault != GrooveFault::none) {
    why = bevel_fault(fault);
    return false;
  }
  const double q_fit = 1.0 / (1.0 + (bevel_plate->rms + bevel->rms + top_plate->rms) / cfg_.ransac_inlier_px);
  const double q_angle = std::min(1.0, angle_between(*bevel_plate, *bevel) / 0.15);
  const double inl = std::min({static_cast<double>(bevel->inliers) / static_cast<double>(i1 - i0), 1.0});
  const double conf = q_fit * q_angle * inl;
  add_feature(out, FeatureName::left_edge, left, right_wall ? conf : 0.8 * conf);
  add_feature(out, FeatureName::right_edge, right, right_wall ? 0.8 * conf : conf);
  add_feature(out, FeatureName::root, seam, 0.8 * conf);  // at the square face: inferred
  out.seam.uv = seam;
  measure_groove(in.sensor, outline, right_wall ? *bevel_plate : *top_plate, in.measured, out);
  return true;
}

}  // namespace seamtrack::vision
