#include "seamtrack/vision/bevel_locator.hpp"

#include <algorithm>
#include <cmath>

#include "seamtrack/vision/corner_fit.hpp"
#include "seamtrack/vision/groove_root.hpp"
#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/joint_checks.hpp"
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

// A square face seen as a jump: consecutive centres this far apart (px) across it.
constexpr double kHiddenFacePx = 8.0;
// Centres this many between the square plate's end and the root, on neither line: the
// face is a wall seen, not hidden.
constexpr int kSeenFacePoints = 3;
// A seen square face: within this of the square plate's normal (in 3-D), judged from
// at least kFaceFitPoints such centres spanning kMinFaceSpanMm (fewer, or closer, are
// stray centres or noise; on tuning scenes V walls read as a face lie 23-87 deg off,
// bevels' faces within 4 deg).
constexpr double kMaxFaceTilt = 20 * kRadPerDegree;
constexpr int kFaceFitPoints = 6;
constexpr double kMinFaceSpanMm = 1.0;
// A bevel end this close (mm) to the square plate's shadow on it ends there (on
// random scenes shadowed ends lie within 0.1 mm of it; the sight line is modelled
// from the camera centre's foot on the laser plane, the camera's own rays along a
// tilted seam differ: ends 0.7-0.8 mm short of it were still shadowed).
constexpr double kShadowMarginMm = 1.0;

const char* bevel_fault(GrooveFault f) noexcept {
  switch (f) {
    case GrooveFault::none: return "";
    case GrooveFault::not_below: return "bevel: the root is not below the plates' edges (a ridge or a flat plate)";
    case GrooveFault::too_deep: return "bevel: deeper than 50 mm below the plates' edges";
    case GrooveFault::wall_angle: return "bevel: a wall at an implausible angle to the plates";
  }
  return "";
}

// Where the bevel (3-D line b0 -> b1) leaves the sight of the sensor's point in the
// laser plane (the foot of the camera centre on it: camera and laser emitter sit
// there) past the square plate's top edge t: its parameter along b0 -> b1, or +inf.
double shadow_on_bevel(const geometry::SensorModel& sensor, const PlateFrame& square, const Vec3& t, const Vec3& b0,
                       const Vec3& b1) noexcept {
  const Vec3 nrm = sensor.plane().normal();
  const Vec3 foot = -nrm / nrm.squaredNorm();
  auto xy = [&](const Vec3& p) { return Vec2(square.along.dot(p - square.origin), square.height(p)); };
  const Vec2 s = xy(foot), e = xy(t), p = xy(b0), q = xy(b1);
  const Vec2 d1 = e - s, d2 = q - p;
  const double den = d1.x() * d2.y() - d1.y() * d2.x();
  if (std::abs(den) < 1e-12) return 1e300;
  const double k = ((p - s).x() * d1.y() - (p - s).y() * d1.x()) / den;  // along p -> q
  const double j = ((p - s).x() * d2.y() - (p - s).y() * d2.x()) / den;  // along s -> e
  return j > 1 ? k : 1e300;                                              // past the edge, seen from the sensor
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

// The square face: the side of the root where the stripe climbs back to half the
// root's depth with the wider step between centres (a jump, a hole, a steep wall; the
// bevel climbs steadily). The bevel's
// top edge: the strongest opposite-curvature turning point on the other side, at least
// a fit's length from the root; the bevel between them, its plate beyond the edge, the
// square plate beyond the face's top (RANSAC fits).
bool BevelLocator::read(const LocatorInput& in, const CornerCandidate& rc, FrameResult& out, const char*& why,
                        bool hidden_face_only) noexcept {
  const double* u = in.measured.u.data();
  const double* v = in.measured.v.data();
  const std::size_t n = in.measured.size;
  const Line2& main = in.candidates.main_line;
  const double sign = in.candidates.groove_sign;
  const double excl = cfg_.corner_exclusion_px, reach = kCornerWindowArms * cfg_.d2_step_px;
  const double ru = rc.uv.x(), root_depth = rc.dev * sign;
  auto depth = [&](std::size_t i) { return sign * main.distance(Vec2(u[i], v[i])); };
  why = "bevel: no square face beside the root";
  if (root_depth <= 0 || n < 2) return false;
  const auto ri = static_cast<std::size_t>(std::lower_bound(u, u + n, ru) - u);
  // Each side: the first centre back above half the root's depth, and the widest step
  // between consecutive centres up to it.
  double widest[2] = {-1, -1};
  std::size_t top_i[2] = {0, 0};
  for (int s = 0; s < 2; ++s) {
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = s == 0 ? (ri >= k + 1 ? ri - 1 - k : n) : ri + k;
      if (i >= n) break;
      const std::size_t j = s == 0 ? i + 1 : (i > 0 ? i - 1 : i);
      if (j < n && j != i) widest[s] = std::max(widest[s], (Vec2(u[i], v[i]) - Vec2(u[j], v[j])).norm());
      if (depth(i) <= 0.5 * root_depth) {
        top_i[s] = i;
        break;
      }
    }
    if (depth(top_i[s]) > 0.5 * root_depth) widest[s] = -1;  // never climbs back
  }
  if (widest[0] < 0 && widest[1] < 0) return false;
  const bool right_wall = widest[1] > widest[0];  // the square face (a jump, a steep wall) right of the root
  why = "bevel: the square face is seen (a wall, not a jump)";
  if (hidden_face_only && widest[right_wall ? 1 : 0] < kHiddenFacePx) return false;
  const double dir = right_wall ? -1.0 : 1.0;  // from the face towards the bevel
  const double min_sep = cfg_.min_segment_points + 2.0 * excl;
  // The bevel's top edge.
  int edge_c = -1;
  for (std::size_t i = 0; i < in.candidates.count; ++i) {
    const CornerCandidate& cd = in.candidates.items[i];
    if (cd.d2 * rc.d2 >= 0 || dir * (cd.uv.x() - ru) < min_sep) continue;
    if (edge_c < 0 || std::abs(cd.d2) > std::abs(in.candidates.items[uz(edge_c)].d2)) edge_c = static_cast<int>(i);
  }
  // Points with u in (a, b), as an index range (u is sorted).
  auto range = [&](double a, double b, std::size_t& i0, std::size_t& i1) {
    i0 = static_cast<std::size_t>(std::upper_bound(u, u + n, std::min(a, b)) - u);
    i1 = static_cast<std::size_t>(std::lower_bound(u, u + n, std::max(a, b)) - u);
    return i1 > i0 && static_cast<int>(i1 - i0) >= cfg_.min_segment_points;
  };
  auto fit = [&](std::size_t i0, std::size_t i1) {
    return ransac_line({u + i0, i1 - i0}, {v + i0, i1 - i0}, cfg_.ransac_inlier_px, cfg_.ransac_iterations,
                       {inliers_.data(), i1 - i0});
  };
  std::size_t i0 = 0, i1 = 0;
  double eu = edge_c >= 0 ? in.candidates.items[uz(edge_c)].uv.x() : 0;
  if (edge_c < 0) {
    // No turning point there (a faint edge): the bevel's side fitted as mostly plate
    // (RANSAC); the edge near its first centre back on that line, walking from the root.
    why = "bevel: no edge on the bevel's side";
    if (!range(ru + dir * excl, ru + dir * reach, i0, i1)) return false;
    const auto side_plate = fit(i0, i1);
    if (!side_plate) return false;
    const double on_plate = kOnPlateInliers * cfg_.ransac_inlier_px;
    bool found = false;
    for (std::size_t k = i0; k < i1 && !found; ++k) {
      const std::size_t i = dir > 0 ? k : i1 - 1 - (k - i0);
      if (dir * (u[i] - ru) >= min_sep && std::abs(side_plate->distance(Vec2(u[i], v[i]))) <= on_plate)
        eu = u[i], found = true;
    }
    if (!found) return false;
  }
  why = "bevel: a plate beside the groove is too short to fit";
  const double face_top = u[top_i[right_wall ? 1 : 0]];
  if (!range(face_top - dir * excl, face_top - dir * reach, i0, i1)) return false;
  const auto top_plate = fit(i0, i1);
  if (!range(eu + dir * excl, eu + dir * reach, i0, i1)) return false;
  const auto bevel_plate = fit(i0, i1);
  why = "bevel: the bevel is too short to fit";
  if (!top_plate || !bevel_plate || !range(ru + dir * excl, eu - dir * excl, i0, i1)) return false;
  const auto bevel = fit(i0, i1);
  if (!bevel) return false;
  const auto edge = intersect(*bevel_plate, *bevel, std::sin(0.03));
  why = "bevel: the bevel does not meet its plate near its edge";
  if (!edge || dir * (edge->x() - ru) <= excl || std::abs(edge->x() - eu) > 2.0 * cfg_.d2_step_px) return false;
  // The square plate's end: where its stripe ends walking towards the bevel.
  const Vec2 jump_top = on_line(*top_plate, face_top);
  const auto top_end = stripe_end_on_line(in.frame, *top_plate, on_line(*top_plate, jump_top.x() - dir * reach),
                                          jump_top, jump_top, cfg_.d2_step_px, in.background);
  const Vec2 top = top_end ? *top_end : on_line(*top_plate, face_top);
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
  // The face's centres between the square plate's end and the root, on neither the bevel
  // nor the plate. A hidden face leaves none (else a V's steep wall is seen); a seen face
  // is square to the plates (a V's wall is not).
  {
    const double lo = std::min(top.x(), edge->x()), hi = std::max(top.x(), edge->x());
    const double d_top = sign * main.distance(top), d_root = sign * main.distance(*root_px);
    const double tol = 2 * cfg_.ransac_inlier_px;
    int seen = 0;
    std::size_t first = 0, last = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 p(u[i], v[i]);
      const double d = (sign * main.distance(p) - d_top) / (d_root - d_top);  // 0 at the top, 1 at the root
      if (p.x() > lo && p.x() < hi && d > 0.25 && d < 0.75 && std::abs(bevel->distance(p)) > tol &&
          std::abs(top_plate->distance(p)) > tol) {
        if (seen++ == 0) first = i;
        last = i;
      }
    }
    why = "bevel: the square face is seen (a wall between the plate's end and the root)";
    if (hidden_face_only && seen >= kSeenFacePoints) return false;
    if (seen >= kFaceFitPoints) {
      const auto f0 = in.sensor.pixel_to_camera(Vec2(u[first], v[first]));
      const auto f1 = in.sensor.pixel_to_camera(Vec2(u[last], v[last]));
      why = "bevel: the square face is not square to the plates (a V's wall)";
      if (!f0 || !f1) return false;
      const Vec3 fd = f1.point - f0.point;
      const double len = fd.norm();
      if (len > kMinFaceSpanMm && std::abs(fd.dot(square.up)) < std::cos(kMaxFaceTilt) * len) return false;
    }
  }
  // The bevel's end, short of the face when the root is open.
  Vec2 bevel_end = *root_px, face_end = *root_px, seam = *root_px;
  const auto from = last_on_line(in.measured, *bevel, edge->x() + dir * excl, root_px->x(), 2 * cfg_.ransac_inlier_px);
  if (from) {
    const auto e = stripe_end_on_line(in.frame, *bevel, *edge, *from, *root_px, 2.0 * excl, in.background);
    if (e && short_of(*bevel, *edge, *root_px, *e) > kWallsMeetPx) {
      const auto e3 = in.sensor.pixel_to_camera(*e);
      if (!e3) return false;
      const Vec3 f3 = t3.point + square.up * square.up.dot(e3.point - t3.point);
      const auto f = in.sensor.camera_to_pixel(f3), m = in.sensor.camera_to_pixel(0.5 * (e3.point + f3));
      if (!f || !m) return false;
      // An end where the sensor's sight (and the laser) passes the square plate's top
      // edge is its shadow, not the opening's edge: the root is not seen.
      const Vec3 bd3 = r3 - b0.point;
      const double t_end = bd3.dot(e3.point - b0.point) / bd3.squaredNorm();
      const double t_shadow = shadow_on_bevel(in.sensor, square, t3.point, b0.point, r3);
      why = "bevel: the bevel ends in the square plate's shadow (the root is not seen)";
      const double length = std::sqrt(bd3.squaredNorm());
      if (t_shadow < 1 && (t_shadow - t_end) * length <= kShadowMarginMm) return false;
      bevel_end = *e, face_end = *f, seam = *m;
    }
  }
  // The bevel's end is the stripe's (glare below a stripe makes a groove of its own).
  why = "bevel: the bevel's end is off the stripe";
  if (distance_to_stripe(in.measured, bevel_end) > kRootReachPx) return false;
  const Vec2 left = right_wall ? *edge : top, right = right_wall ? top : *edge;
  const GrooveOutline outline{left, right_wall ? bevel_end : face_end, right_wall ? face_end : bevel_end, right};
  const GrooveFault fault = check_groove(in.sensor, outline, seam, kBevelLimits);
  if (fault != GrooveFault::none) {
    why = bevel_fault(fault);
    return false;
  }
  measure_groove(in.sensor, outline, right_wall ? *bevel_plate : *top_plate, in.measured, out);
  why = "bevel: a root opening over 3.5 mm or plates more than 2.5 mm apart (not a groove)";
  if (!plausible_measures(out)) return false;
  const double q_fit = 1.0 / (1.0 + (bevel_plate->rms + bevel->rms + top_plate->rms) / cfg_.ransac_inlier_px);
  const double q_angle = std::min(1.0, angle_between(*bevel_plate, *bevel) / 0.15);
  const double inl = std::min({static_cast<double>(bevel->inliers) / static_cast<double>(i1 - i0), 1.0});
  const double conf = q_fit * q_angle * inl;
  add_feature(out, FeatureName::left_edge, left, right_wall ? conf : 0.8 * conf);
  add_feature(out, FeatureName::right_edge, right, right_wall ? 0.8 * conf : conf);
  add_feature(out, FeatureName::root, seam, 0.8 * conf);  // at the square face: inferred
  out.seam.uv = seam;
  return true;
}

}  // namespace seamtrack::vision
