#include "seamtrack/vision/lap_locator.hpp"

#include <algorithm>
#include <cmath>

#include "seamtrack/vision/corner_fit.hpp"
#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/joint_measure.hpp"

namespace seamtrack::vision {

using geometry::Vec2;
using geometry::Vec3;

namespace {
constexpr double kMinStepNoise = 8.0;     // find_step: the smallest offset, in fit residuals ...
constexpr double kMinStepInliers = 3.0;   // ... and in RANSAC inlier widths
constexpr double kStepMaxAngle = 0.05;    // find_step: the two sides' largest angle, rad
constexpr int kMaxStepTests = 64;         // find_step: splits fitted at most
constexpr double kOffPlateInliers = 4.0;  // a face centre: off both plates' lines by this many inlier widths
constexpr int kMinFacePoints = 4;         // a seen face: at least this many centres ...
constexpr double kMinFaceShare = 0.4;     // ... over this share of the step's height
constexpr double kMinFaceAngle = 0.6;     // ... at least this steep to the plates, rad
constexpr double kNearStripePx = 3.0;     // the root: within the edge-root distance plus this of a centre
constexpr double kMaxStartSlack = 0.25;   // hidden_root: the lower stripe's start off the corner, in step heights ...
constexpr double kStartSlackMm = 0.2;     // ... plus this
constexpr double kMaxHidden = 2.0;        // hidden_root: the lower plate hidden behind the edge, in step heights
constexpr double kFaceMinGrey = 12;       // hidden_root: a grazing face's faint light above the background ...
constexpr double kFaceLitShare = 0.6;     // ... along this share of the segment from E to the lower start ...
constexpr double kFaceSkipPx = 4;         // ... its ends left out
constexpr double kMinCross = 1e-12;       // hidden_root: the view's ray and the lower plate not parallel
constexpr double kSquareEdgePx = 1.5;     // hidden_root: the lower start this close to the edge's foot: a square edge
}  // namespace

LapLocator::LapLocator(const VisionSettings& config, int width)
    : cfg_(config.features),
      min_jump_px_(3 * config.stripe.neighbour_max_jump_px),
      pieces_(config.features, width),
      surfaces_(config.features, width) {}

bool LapLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  int le = -1, rs = -1;
  if (find_break(in.measured, cfg_, min_jump_px_, le, rs) || find_face(in.candidates, in.measured, le, rs))
    return read(in, le, rs, false, out);
  if (find_step(in.measured, le, rs)) return read(in, le, rs, true, out);
  return no_features(out, in.candidates.count == 0 ? "no turning point in the stripe" : "lap: no step in the stripe");
}

// The step face seen: the adjacent pair of opposite-curvature turning points with the
// largest combined second difference; the pieces split around them.
bool LapLocator::find_face(const CornerCandidates& cs, const Polyline& measured, int& left_end,
                           int& right_start) const noexcept {
  int a = -1;
  double best = 0;
  for (std::size_t i = 0; i + 1 < cs.count; ++i) {
    const CornerCandidate &p = cs.items[i], &q = cs.items[i + 1];
    if (p.d2 * q.d2 >= 0) continue;
    const double s = std::abs(p.d2) + std::abs(q.d2);
    if (s > best) best = s, a = static_cast<int>(i);
  }
  if (a < 0) return false;
  const double u0 = cs.items[uz(a)].uv.x(), u1 = cs.items[uz(a + 1)].uv.x();
  left_end = right_start = -1;
  for (std::size_t i = 0; i < measured.size; ++i) {
    if (measured.u[i] <= u0) left_end = static_cast<int>(i);
    if (measured.u[i] >= u1 && right_start < 0) right_start = static_cast<int>(i);
  }
  return left_end >= cfg_.min_segment_points - 1 && right_start > left_end &&
         static_cast<int>(measured.size) - right_start >= cfg_.min_segment_points;
}

// The seen face: the centres between the pieces' ends off both plates' lines, a
// straight line steep to the plates over a good share of the step.
bool LapLocator::face_line(const Polyline& measured, const StripePieces& p, Line2& face) const noexcept {
  const double off = kOffPlateInliers * cfg_.ransac_inlier_px;
  const double u0 = std::min(p.ends[0].x(), p.ends[1].x()), u1 = std::max(p.ends[0].x(), p.ends[1].x());
  std::size_t i0 = measured.size, i1 = 0;
  for (std::size_t i = 0; i < measured.size; ++i) {
    const Vec2 q(measured.u[i], measured.v[i]);
    if (q.x() < u0 - 1 || q.x() > u1 + 1) continue;
    if (std::abs(p.lines[0].distance(q)) <= off || std::abs(p.lines[1].distance(q)) <= off) continue;
    i0 = std::min(i0, i), i1 = i + 1;
  }
  if (i1 <= i0 || static_cast<int>(i1 - i0) < kMinFacePoints) return false;
  const auto l = fit_line({measured.u.data() + i0, i1 - i0}, {measured.v.data() + i0, i1 - i0});
  if (!l || l->rms > cfg_.ransac_inlier_px) return false;
  if (angle_between(*l, p.lines[0]) < kMinFaceAngle || angle_between(*l, p.lines[1]) < kMinFaceAngle) return false;
  const Vec2 a(measured.u[i0], measured.v[i0]), b(measured.u[i1 - 1], measured.v[i1 - 1]);
  const double step = std::abs(p.lines[1].distance(on_line(p.lines[0], 0.5 * (a.x() + b.x()))));
  if (std::abs(l->along(b) - l->along(a)) < kMinFaceShare * step) return false;
  face = *l;
  return true;
}

// The face's corners with the plates, within the pieces' ends' span (a line through a
// rounded edge and the blur of a wide stripe's corner meets the plates far outside it).
bool LapLocator::face_meets(const StripePieces& p, const Line2& face, int up, Vec2& root, Vec2& edge) const noexcept {
  const auto r = intersect(face, p.lines[1 - up]), e = intersect(face, p.lines[up]);
  if (!r || !e) return false;
  const double slack = cfg_.corner_exclusion_px;
  const double u0 = std::min(p.ends[0].x(), p.ends[1].x()) - slack, u1 = std::max(p.ends[0].x(), p.ends[1].x()) + slack;
  if (r->x() < u0 || r->x() > u1 || e->x() < u0 || e->x() > u1) return false;
  root = *r, edge = *e;
  return true;
}

bool LapLocator::read(const LocatorInput& in, int left_end, int right_start, bool step_only,
                      FrameResult& out) noexcept {
  StripePieces p;
  if (!pieces_.fit(in, left_end, right_start, step_only, p, out)) return false;
  // The upper plate: the piece on the camera's side of the other's line.
  const int far = far_side(in.sensor, p.lines[1]);
  if (far == 0) return no_features(out, "lap: the plates do not triangulate");
  const int up = far * p.lines[1].distance(p.ends[0]) < 0 ? 0 : 1;
  const Line2 &upper = p.lines[up], &lower = p.lines[1 - up];
  const int away = up == 0 ? -1 : 1;  // from the step over the upper plate
  if (std::abs(lower.distance(p.ends[up])) < kMinStepInliers * cfg_.ransac_inlier_px)
    return no_features(out, "lap: no step between the pieces (one surface)");
  Vec2 edge = p.ends[up], root;
  double conf = p.confidence;
  Line2 face;
  if (!step_only && face_line(in.measured, p, face) && face_meets(p, face, up, root, edge)) {
  } else if (!hidden_root(in, p, up, step_only, root, out)) {
    return false;
  } else {
    conf *= 0.8;  // inferred
  }
  if (surfaces_.returns_to(in.measured, upper, lower, edge.x(), away))
    return no_features(out, "lap: the stripe steps back to the lower surface beyond the upper plate (a raised block)");
  const std::size_t n = in.measured.size;
  if (root.x() < in.measured.u[0] || root.x() > in.measured.u[n - 1] ||
      distance_to_stripe(in.measured, root) > (edge - root).norm() + kNearStripePx)
    return no_features(out, "lap: the inner corner lies off the stripe");
  add_feature(out, FeatureName::edge, edge, p.confidence);
  add_feature(out, FeatureName::root, root, conf);
  out.seam.uv = root;
  measure_step(in.sensor, root, upper, out);
  return true;
}

// The step face unseen. The upper plate's silhouette: its last centre before the break
// (over a rounded edge the stripe bends down past the line's end), E. The camera's foot
// on the laser plane is where the plane is seen and lit from, in the plane: on the lower
// plate's side of the face (square to the lower plate through E's foot) it sees the
// corner, and the lower plate's stripe starts at the root (one that starts further off
// than an edge's rounding hides: the plates are apart, not a lap); on the upper side the
// corner is hidden and the root is E's foot (a square edge), the lower stripe starting
// at most kMaxHidden step heights further.
bool LapLocator::hidden_root(const LocatorInput& in, const StripePieces& p, int up, bool step_only, Vec2& root,
                             FrameResult& out) const noexcept {
  const Line2& lower = p.lines[1 - up];
  const auto l0 = in.sensor.pixel_to_camera(lower.at(-50)), l1 = in.sensor.pixel_to_camera(lower.at(50));
  if (!l0 || !l1) return no_features(out, "lap: the lower plate does not triangulate");
  Vec3 e = p.ends_xyz[up];
  const std::size_t last = up == 0 ? uz(p.split[0]) : uz(p.split[1]);
  const Vec2 tip(in.measured.u[last], in.measured.v[last]);
  if (!step_only && std::abs(p.lines[up].distance(tip)) > kOffPlateInliers * cfg_.ransac_inlier_px)
    if (const auto h = in.sensor.pixel_to_camera(tip)) e = h.point;
  const Vec3 d = (l1.point - l0.point).normalized();
  const Vec3 foot = l0.point + d * d.dot(e - l0.point), start = p.ends_xyz[1 - up];
  const double height = (e - foot).norm();
  const Vec3 n = in.sensor.plane().normal(), view = -n / n.squaredNorm();
  const double towards_lower = up == 0 ? 1.0 : -1.0;  // along the lower line's direction (+u)
  const double s = towards_lower * d.dot(start - foot);
  const bool sees_corner = towards_lower * d.dot(view - foot) > 0;
  // Seen from the lower side, the lower stripe starts at the corner, or past it by what
  // an edge's rounding hides; further off, the plates are apart (a gap, a butt joint).
  // Seen from the upper side, the edge hides the lower plate over at most kMaxHidden
  // step heights (a view at most ~63 degrees off the plate's normal).
  const double slack = (sees_corner ? kMaxStartSlack : kMaxHidden) * height + kStartSlackMm;
  if (!step_only && std::abs(s) > slack)
    return no_features(out, "lap: the lower plate starts further from the step than its edge hides (a gap, not a lap)");
  const auto f = in.sensor.camera_to_pixel(foot);
  if (!f) return no_features(out, "lap: the inner corner does not project");
  // Where the lower stripe's start and E's foot agree the edge is square: the foot is
  // the sharper of the two (the start's half-brightness point leans on the stripe's width).
  const Vec2& lower_start = p.ends[1 - up];
  bool start_is_root = sees_corner && (lower_start - *f).norm() > kSquareEdgePx;
  if (!sees_corner) {
    // A square edge hides the lower plate up to G, where the ray from the view past E
    // meets it, and the stripe starts there. One that starts clearly beyond G is not
    // hidden by the edge: the face leans back (sheared) steeper than the view, in view
    // however dim, and the stripe starts at the corner.
    const Vec3 r = e - view, m = d.cross(r);
    if (m.squaredNorm() > kMinCross) {
      const Vec3 g = view + r * ((view - l0.point).cross(d).dot(m) / m.squaredNorm());
      const auto gp = in.sensor.camera_to_pixel(g);
      start_is_root = gp && towards_lower * d.dot(start - g) > 0 && (lower_start - *gp).norm() > kSquareEdgePx;
      // Where the stripe starts at G, a faint light from E down to it is a sheared face
      // seen at a grazing angle: the corner is its end; a square edge's is dark there.
      const auto ep = in.sensor.camera_to_pixel(e);
      if (!start_is_root && ep &&
          lit_share(in.frame, *ep, lower_start, in.background + kFaceMinGrey, kFaceSkipPx) >= kFaceLitShare)
        start_is_root = true;
    }
  }
  root = start_is_root && !step_only ? lower_start : *f;
  return true;
}

// A step in an otherwise straight stripe, too small for the corner pair (a thin
// sheet's lap): the split between consecutive points where a straight line on each
// side, over two_line_score's window, leaves the largest offset across it, when that
// offset is well above both fits' residuals and the sides are nearly parallel.
bool LapLocator::find_step(const Polyline& measured, int& left_end, int& right_start) const noexcept {
  const double* u = measured.u.data();
  const double* v = measured.v.data();
  const std::size_t n = measured.size;
  const double w = kCornerWindowArms * cfg_.d2_step_px;
  const double min_step = kMinStepInliers * cfg_.ransac_inlier_px;
  const double* e = u + n;
  double best = 0;
  int evaluated = 0;
  left_end = right_start = -1;
  // A wide stripe's centre crosses a step over a few columns: the jump is taken over
  // `s` points each side, and those points are left out of the fits.
  const auto s = static_cast<std::size_t>(std::max(1, cfg_.corner_exclusion_px));
  for (std::size_t i = s + 1; i + s < n && evaluated < kMaxStepTests; ++i) {
    if (std::abs(v[i + s - 1] - v[i - 1 - s]) < 0.5 * min_step) continue;                 // cheap pre-test of the jump
    if (std::abs(v[i + s - 1] - v[i - 1 - s]) < std::abs(v[i + s] - v[i - s])) continue;  // not its middle
    ++evaluated;
    const auto i0 = static_cast<std::size_t>(std::lower_bound(u, e, u[i - 1] - w) - u);
    const auto i1 = static_cast<std::size_t>(std::upper_bound(u, e, u[i] + w) - u);
    if (static_cast<int>(i - s - i0) < cfg_.min_segment_points ||
        static_cast<int>(i1 - i - s) < cfg_.min_segment_points)
      continue;
    const auto l = fit_line({u + i0, i - s - i0}, {v + i0, i - s - i0});
    const auto r = fit_line({u + i + s, i1 - i - s}, {v + i + s, i1 - i - s});
    if (!l || !r || angle_between(*l, *r) > kStepMaxAngle) continue;
    const Vec2 mid(0.5 * (u[i - 1] + u[i]), 0.5 * (v[i - 1] + v[i]));
    const double offset = std::abs(l->distance(r->foot(mid)));
    const double noise = std::max({l->rms, r->rms, 0.1});
    if (offset < min_step || offset < kMinStepNoise * noise) continue;
    if (offset / noise > best)
      best = offset / noise, left_end = static_cast<int>(i - 1), right_start = static_cast<int>(i);
  }
  return left_end >= 0;
}

}  // namespace seamtrack::vision
