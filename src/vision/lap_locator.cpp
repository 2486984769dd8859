#include "seamtrack/vision/lap_locator.hpp"

#include <algorithm>
#include <cmath>

#include "seamtrack/vision/corner_fit.hpp"
#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/joint_measure.hpp"
#include "seamtrack/vision/median.hpp"

namespace seamtrack::vision {

using geometry::Vec2;
using geometry::Vec3;

namespace {
constexpr double kMinStepNoise = 8.0;    // find_step: the smallest offset, in fit residuals ...
constexpr double kMinStepInliers = 3.0;  // ... and in RANSAC inlier widths
constexpr double kStepMaxAngle = 0.05;   // find_step: the two sides' largest angle, rad
constexpr int kMaxStepTests = 64;        // find_step: splits fitted at most
constexpr double kOffPlateInliers =
    4.0;  // hidden_root: a rounded edge's tip, off the plate's line by this many inlier widths
constexpr double kMinFaceAngle = 0.6;     // face_rows: the face at least this steep to the plates, rad
constexpr double kNearStripePx = 3.0;     // the root: within the edge-root distance plus this of a centre
constexpr double kMaxStartSlack = 0.25;   // hidden_root: the lower stripe's start off the corner, in step heights ...
constexpr double kStartSlackMm = 0.2;     // ... plus this
constexpr double kMaxHidden = 2.0;        // hidden_root: the lower plate hidden behind the edge, in step heights
constexpr double kMinCross = 1e-12;       // hidden_root: the view's ray and the lower plate not parallel
constexpr double kSquareEdgePx = 1.0;     // hidden_root: the lower start this close to the edge's foot: a square edge
constexpr double kMaxHiddenSpanPx = 1.0;  // hidden_root: the hidden corner's range (square .. along the view), at most
constexpr double kMaxStartOffGPx = 2.0;  // ... the lower stripe starting this close to G (further: a sheared face, lit)
constexpr double kFaceRowGrey = 12;      // face_rows: a row's face light above the background, at least
constexpr double kFaceRowShare = 0.6;    // ... in this share of the rows between the plates' stripes
constexpr int kMinFaceRows = 4;          // ... and at least this many
constexpr double kFaceRowOutlierPx = 1.0;  // ... RANSAC's inlier distance
constexpr double kFaceRowRmsPx = 1.0;      // ... the rest straight within this
constexpr double kFaceRowSpan = 0.4;       // ... over this share of the step's rows
constexpr double kFaceRootSlackPx =
    3;  // the face's corner with the lower plate this close to its stripe's start (+ FWHM/2)
constexpr double kMaxPlatesAngle = 0.8;  // read: the plates' 3-D lines at most this far from parallel, rad
constexpr double kMaxFaceSlant = 2.0;    // read: the edge-root distance, at most this many step heights (+ FWHM)
constexpr double kDefaultFwhmPx = 6;     // stripe_fwhm: when the profile cannot be measured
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

// The face's corners with the plates (face_rows): the root near the lower stripe's start
// (its half-light point leans on the face's light by up to half a FWHM), the edge near
// the upper piece's end (a rounded edge's line meets the plate beyond the arc).
bool LapLocator::face_corners(const StripePieces& p, const Line2& face, int up, Vec2& root, Vec2& edge) const noexcept {
  const auto r = intersect(face, p.lines[1 - up]), e = intersect(face, p.lines[up]);
  if (!r || !e) return false;
  const double slack = kFaceRootSlackPx + 0.5 * fwhm_;
  if ((*r - p.ends[1 - up]).norm() > slack || (*e - p.ends[up]).norm() > slack + 0.5 * (*e - *r).norm()) return false;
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
  fwhm_ = stripe_fwhm(in, lower, p.ends[1 - up], away);
  if (!step_only)
    for (int k = 0; k < 2; ++k) {
      p.ends[k] = stripe_end(in, p.lines[k], p.ends[k], k == 0 ? 1 : -1);
      const auto h = in.sensor.pixel_to_camera(p.ends[k]);
      if (!h) return no_features(out, "the stripe ends do not triangulate");
      p.ends_xyz[k] = h.point;
    }
  Vec2 edge = p.ends[up], root;
  double conf = p.confidence;
  Line2 face;
  if (!step_only && face_rows(in, p, up, face) && face_corners(p, face, up, root, edge)) {
  } else if (!hidden_root(in, p, up, step_only, root, out)) {
    return false;
  } else {
    edge = p.ends[up];
    conf *= 0.8;  // inferred
  }
  // A lap's plates are parallel (3-D, in the laser plane): two lines far from it are
  // no lap (streaks of spatter with the laser off).
  {
    const auto u0 = in.sensor.pixel_to_camera(upper.at(-50)), u1 = in.sensor.pixel_to_camera(upper.at(50));
    const auto w0 = in.sensor.pixel_to_camera(lower.at(-50)), w1 = in.sensor.pixel_to_camera(lower.at(50));
    if (!u0 || !u1 || !w0 || !w1) return no_features(out, "lap: the plates do not triangulate");
    const double c = std::abs((u1.point - u0.point).normalized().dot((w1.point - w0.point).normalized()));
    if (c < std::cos(kMaxPlatesAngle)) return no_features(out, "lap: the plates are not parallel");
  }
  // The edge face stands steep on the lower plate (square, sheared to 25 degrees, seen
  // turned by 15): an edge far along the plate from the corner is no step face (lines
  // fitted to spatter with the laser off).
  if ((edge - root).norm() > kMaxFaceSlant * std::abs(lower.distance(edge)) + fwhm_)
    return no_features(out, "lap: the edge and the inner corner make no step face");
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

// No light found on the step face. The upper plate's silhouette: its last centre before
// the break (over a rounded edge the stripe bends down past the line's end), E. The
// camera's foot on the laser plane is where the plane is seen and lit from, in the
// plane: on the lower plate's side of the face (square to the lower plate through E's
// foot) it sees the corner; on the upper side the corner may be hidden. Where the
// corner cannot be pinned within a pixel from the lines, refused: a refusal is better
// than a guess.
bool LapLocator::hidden_root(const LocatorInput& in, const StripePieces& p, int up, bool step_only, Vec2& root,
                             FrameResult& out) const noexcept {
  const Line2& lower = p.lines[1 - up];
  const auto l0 = in.sensor.pixel_to_camera(lower.at(-50)), l1 = in.sensor.pixel_to_camera(lower.at(50));
  if (!l0 || !l1) return no_features(out, "lap: the lower plate does not triangulate");
  Vec3 e = p.ends_xyz[up];
  const std::size_t last = up == 0 ? uz(p.split[0]) : uz(p.split[1]);
  const Vec2 tip(in.measured.u[last], in.measured.v[last]);
  if (!step_only && !cfg_.lap_square_edge &&
      std::abs(p.lines[up].distance(tip)) > kOffPlateInliers * cfg_.ransac_inlier_px)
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
  // Seen from the lower side: the corner is where the lower stripe starts; E's foot,
  // the sharper, where the two agree (the start's half-light point leans on the
  // stripe's width and the face's light, E's foot on the edge's rounding).
  // A sheared or rounded edge's face is in view from here: light on it not read
  // (face_rows), the start leans on it by more than a pixel.
  if (sees_corner) {
    const bool agree = step_only || (p.ends[1 - up] - *f).norm() <= kSquareEdgePx;
    if (!agree && !cfg_.lap_square_edge)
      return no_features(out, "lap: the face in view not read, and the lower stripe's start off the edge's foot");
    root = agree ? *f : p.ends[1 - up];
    return true;
  }
  if (!step_only) {
    // Seen from the upper side with no light on the face (face_rows): the edge hides
    // the lower plate up to G, where the ray from the view past E meets it, and the
    // stripe starts there (further on: a face in view but not read). The corner lies
    // between E's foot (a square edge) and G (a face sheared back as steep as the
    // view): E's foot where the edge is known square (features.lap_square_edge), else
    // the range's middle where it is at most a pixel long, else refused.
    const Vec3 r = e - view, m = d.cross(r);
    if (m.squaredNorm() <= kMinCross) return no_features(out, "lap: the view runs along the lower plate");
    const Vec3 g = view + r * ((view - l0.point).cross(d).dot(m) / m.squaredNorm());
    const auto gp = in.sensor.camera_to_pixel(g);
    // A square edge's face is out of view from here: only a gap moves the start off G.
    const double off = cfg_.lap_square_edge ? kMaxStartOffGPx + 0.5 * fwhm_ : kMaxStartOffGPx;
    if (!gp || (*gp - p.ends[1 - up]).norm() > off)
      return no_features(out, "lap: the lower stripe starts off where the edge hides it (the face unread)");
    if (cfg_.lap_square_edge) {
      root = *f;
      return true;
    }
    if ((*gp - *f).norm() > kMaxHiddenSpanPx)
      return no_features(out, "lap: the edge face hides the inner corner (its angle unknown)");
    root = 0.5 * (*gp + *f);
    return true;
  }
  root = *f;
  return true;
}

// The stripe's FWHM across the lower plate's line, px: the median over a few columns
// into the lower piece (the face's exclusion band and the corner's slack scale with it).
double LapLocator::stripe_fwhm(const LocatorInput& in, const Line2& lower, const Vec2& start, int away) const noexcept {
  constexpr int kCols = 5, kReach = 24;
  double w[kCols];
  int n = 0;
  const common::ImageView& f = in.frame;
  for (int k = 0; k < kCols; ++k) {
    const int c = static_cast<int>(std::lround(start.x())) - away * (8 + 4 * k);
    if (c < 0 || c >= f.width) continue;
    const Vec2 q = on_line(lower, c);
    const int r0 = static_cast<int>(std::lround(q.y()));
    int peak_r = -1;
    double peak = 0;
    for (int r = std::max(0, r0 - 3); r <= std::min(f.height - 1, r0 + 3); ++r)
      if (f.at(r, c) - in.background > peak) peak = f.at(r, c) - in.background, peak_r = r;
    if (peak_r < 0 || peak <= kFaceRowGrey) continue;
    const double half = 0.5 * peak;
    auto crossing = [&](int dir) {
      for (int r = peak_r + dir; r >= 0 && r < f.height && std::abs(r - peak_r) <= kReach; r += dir) {
        const double a = f.at(r, c) - in.background;
        if (a < half) {
          const double b = f.at(r - dir, c) - in.background;
          return r - dir + dir * (b - half) / std::max(1e-9, b - a);
        }
      }
      return static_cast<double>(peak_r + dir * kReach);
    };
    w[n++] = crossing(+1) - crossing(-1);
  }
  if (n == 0) return kDefaultFwhmPx;
  return median_in_place(w, n) * std::abs(lower.dir.x());  // across the line, not down the column
}

// A piece's end along its line: where the light (the brightest within 2 px across)
// falls to half the plate's, that level taken from 1.5 FWHM back (next to the end the
// blur has dimmed it, and half of a dimmed level lies out beyond the end).
Vec2 LapLocator::stripe_end(const LocatorInput& in, const Line2& line, const Vec2& from, int dir) const noexcept {
  const common::ImageView& f = in.frame;
  auto amp = [&](int c) {
    if (c < 0 || c >= f.width) return 0.0;
    const int r0 = static_cast<int>(std::lround(on_line(line, c).y()));
    double best = 0;
    for (int r = std::max(0, r0 - 2); r <= std::min(f.height - 1, r0 + 2); ++r)
      best = std::max(best, f.at(r, c) - in.background);
    return best;
  };
  const int back = static_cast<int>(std::lround(1.5 * fwhm_)) + 2;
  const int c0 = static_cast<int>(std::lround(from.x())) - dir * back;
  double ref[9];
  for (int j = 0; j < 9; ++j) ref[j] = amp(c0 - dir * j);
  const double half = 0.5 * median_in_place(ref, 9);
  double prev = amp(c0);
  if (prev < half) return from;
  for (int c = c0, k = 0; k < 2 * back + 8; ++k, c += dir) {
    const double next = amp(c + dir);
    if (next < half) return on_line(line, c + dir * (prev - half) / std::max(1e-9, prev - next));
    prev = next;
  }
  return from;
}

// The step face's light row by row between the plates' stripes (a steep face has few
// columns, and there the column centres lie on the plates): per row the brightest
// pixel between E, E's foot and the lower stripe's start (a FWHM to each side), off
// both plates' stripes by a FWHM, and its centroid over the pixels above half its
// level; a straight line through them over most of those rows.
bool LapLocator::face_rows(const LocatorInput& in, const StripePieces& p, int up, Line2& face) noexcept {
  const Line2 &upper = p.lines[up], &lower = p.lines[1 - up];
  const Vec2 e = p.ends[up], s = p.ends[1 - up], foot = lower.foot(e);
  const common::ImageView& f = in.frame;
  const double clear = fwhm_ + 1;
  const double su = upper.distance(s) > 0 ? 1 : -1, sl = lower.distance(e) > 0 ? 1 : -1;
  const int c0 = std::max(0, static_cast<int>(std::floor(std::min({e.x(), s.x(), foot.x()}) - fwhm_)));
  const int c1 = std::min(f.width - 1, static_cast<int>(std::ceil(std::max({e.x(), s.x(), foot.x()}) + fwhm_)));
  const int r0 = std::max(0, static_cast<int>(std::floor(std::min(e.y(), s.y()))));
  const int r1 = std::min(f.height - 1, static_cast<int>(std::ceil(std::max(e.y(), s.y()))));
  int rows = 0;
  std::size_t n = 0;
  // A row's light: 3 rows by 3 columns averaged (speckle), above the background.
  auto light = [&](int r, int c) {
    double sum = 0;
    int k = 0;
    for (int rr = std::max(0, r - 1); rr <= std::min(f.height - 1, r + 1); ++rr)
      for (int cc = std::max(0, c - 1); cc <= std::min(f.width - 1, c + 1); ++cc) sum += f.at(rr, cc), ++k;
    return sum / k - in.background;
  };
  for (int r = r0; r <= r1 && n < kMaxFaceRows; ++r) {
    auto free = [&](int c) {
      const Vec2 q(c, r);
      return su * upper.distance(q) > clear && sl * lower.distance(q) > clear;
    };
    int best_c = -1, k0 = 0;
    double best = 0;
    for (int c = c0; c <= c1; ++c) {
      if (!free(c)) continue;
      const double a = light(r, c);
      ++k0;
      if (a > best) best = a, best_c = c;
    }
    if (k0 == 0) continue;
    ++rows;
    if (best_c < 0 || best < kFaceRowGrey) continue;
    double sw = 0, sx = 0;
    for (int dir : {-1, 1})
      for (int c = dir < 0 ? best_c : best_c + 1; c >= c0 && c <= c1 && free(c); c += dir) {
        const double a = light(r, c) - 0.5 * best;
        if (a < 0) break;
        sw += a, sx += a * c;
      }
    if (sw <= 0) continue;
    face_x_[n] = sx / sw, face_y_[n] = r;
    ++n;
  }
  if (static_cast<int>(n) < kMinFaceRows || static_cast<double>(n) < kFaceRowShare * rows) return false;
  const auto l = ransac_line({face_x_.data(), n}, {face_y_.data(), n}, kFaceRowOutlierPx, cfg_.ransac_iterations,
                             {face_in_.data(), n});
  if (!l || l->inliers < kMinFaceRows || l->inliers < kFaceRowShare * rows || l->rms > kFaceRowRmsPx) return false;
  // The inliers' rows cover a good share of the step (a short run's slope does not
  // carry to the corner).
  double y0 = face_y_[n - 1], y1 = face_y_[0];
  for (std::size_t i = 0; i < n; ++i)
    if (face_in_[i]) y0 = std::min(y0, face_y_[i]), y1 = std::max(y1, face_y_[i]);
  if (y1 - y0 < kFaceRowSpan * std::abs(s.y() - e.y())) return false;
  if (angle_between(*l, upper) < kMinFaceAngle || angle_between(*l, lower) < kMinFaceAngle) return false;
  face = *l;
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
