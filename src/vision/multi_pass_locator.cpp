#include "seamtrack/vision/multi_pass_locator.hpp"

#include <algorithm>
#include <cmath>

#include "seamtrack/vision/joint_checks.hpp"
#include "seamtrack/vision/joint_measure.hpp"

namespace seamtrack::vision {

using geometry::Vec2;

namespace {

// A wall's points: between these fractions of its side's deepest deviation (clear of the
// rounded top edge and of the beads at its foot).
constexpr double kWallFrom = 0.15, kWallTo = 0.85;
constexpr int kMinWallPoints = 3;
// Plate points: up to this many main-line tolerances off the main line.
constexpr double kPlateTolerances = 3;
// Below this the wall runs along its plate: no top edge.
constexpr double kMinWallAngleRad = 0.2;
// A multi-pass groove in 3-D: deeper than this below the plates' line (the beads fill it
// no higher), top width within these bounds.
constexpr double kMinDepthMm = 1.0;
constexpr double kMinWidthMm = 3.0, kMaxWidthMm = 60.0;
// Holes longer than this many columns count as unseen; at most this share of the groove.
constexpr double kHoleColumns = 1.5;
constexpr double kMaxUnseen = 0.3;
// A wall's column whose centre is this many main-line tolerances off the wall's line
// does not show the wall; more than this many such columns: the outline is unknown.
constexpr double kFoldTolerances = 4;
constexpr int kMaxFoldColumns = 3;
// A steep wall's drop: the top edge is in the hole it leaves, if no longer than this.
constexpr double kMaxEdgeHole = 6;

}  // namespace

MultiPassLocator::MultiPassLocator(const VisionSettings& config, int width)
    : cfg_(config.features), mask_(static_cast<std::size_t>(width), 0) {}

bool MultiPassLocator::top_edge(const Polyline& m, const Line2& main, double sign, double border_u, double mid_u,
                                int dir, Vec2& edge) noexcept {
  const std::size_t n = m.size;
  const double* u = m.u.data();
  const double* v = m.v.data();
  auto outside = [&](double at, double from) { return dir < 0 ? at < from : at > from; };
  // The deepest point between the border and the groove's middle.
  double deepest = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (outside(u[i], mid_u) && !outside(u[i], border_u))
      deepest = std::max(deepest, sign * main.distance({u[i], v[i]}));
  int plate = 0, wall = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = sign * main.distance({u[i], v[i]});
    const bool on_plate = outside(u[i], border_u) && std::abs(d) <= kPlateTolerances * cfg_.main_line_tolerance_px;
    mask_[i] = on_plate;
    plate += on_plate;
  }
  const auto plate_line = fit_line(m.us(), m.vs(), {mask_.data(), n});
  // Inwards from the border to the middle: the wall's first stretch within the depth
  // range, and the first point down it (where the plate ends) after the last above it.
  double jump_u = border_u, shallow_u = border_u;
  bool jumped = false, past = false;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = dir < 0 ? k : n - 1 - k;
    mask_[i] = 0;
    if (outside(u[i], border_u) || !outside(u[i], mid_u)) continue;
    const double d = sign * main.distance({u[i], v[i]});
    if (!jumped && d >= kWallFrom * deepest) jump_u = u[i], jumped = true;
    if (!jumped) shallow_u = u[i];
    past = past || d > kWallTo * deepest;
    mask_[i] = !past && d >= kWallFrom * deepest;
    wall += mask_[i];
  }
  if (plate < cfg_.min_segment_points || !plate_line || !jumped) return false;
  if (wall < kMinWallPoints) {
    // A wall too steep (or too dark) to fit: the plate ends where it drops, in the
    // middle of the hole the drop leaves (a short one: else the edge is unknown).
    if (std::abs(jump_u - shallow_u) > kMaxEdgeHole) return false;
    edge = on_line(*plate_line, 0.5 * (jump_u + shallow_u));
    return true;
  }
  const auto wall_line = fit_line(m.us(), m.vs(), {mask_.data(), n});
  if (!wall_line || angle_between(*plate_line, *wall_line) < kMinWallAngleRad) return false;
  const auto x = intersect(*plate_line, *wall_line);
  if (!x) return false;
  edge = *x;
  // Down to its foot (the side's deepest depth) the wall's columns show the wall: a
  // measured centre off its line there is a bead seen under an overhanging wall (the
  // image folds) or a wall not seen at all; either way the groove's outline is unknown.
  const Vec2 step = wall_line->dir * (wall_line->dir.dot(main.normal()) * sign > 0 ? 1.0 : -1.0);
  const double per_px = sign * main.normal().dot(step);
  const double foot_u = (edge + step * ((deepest - sign * main.distance(edge)) / std::max(per_px, 1e-9))).x();
  int off = 0;
  for (std::size_t i = 0; i < n; ++i)
    off += std::min(edge.x(), foot_u) < u[i] && u[i] < std::max(edge.x(), foot_u) &&
           std::abs(wall_line->distance({u[i], v[i]})) > kFoldTolerances * cfg_.main_line_tolerance_px;
  folded_ = folded_ || off > kMaxFoldColumns;
  return true;
}

bool MultiPassLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  const CornerCandidates& cs = in.candidates;  // b1, bottom, b2, gravity-centre foot
  const Line2& main = cs.main_line;
  const Polyline& m = in.measured;
  const double sign = cs.groove_sign;
  if (far_side(in.sensor, main) != (sign > 0 ? 1 : -1))
    return no_features(out, "the profile rises above the plates' line (a raised block), not a groove");
  const double b1 = cs.items[0].uv.x(), b2 = cs.items[2].uv.x(), mid = 0.5 * (b1 + b2);
  Vec2 le, re;
  folded_ = false;
  if (!top_edge(m, main, sign, b1, mid, -1, le) || !top_edge(m, main, sign, b2, mid, 1, re) || re.x() <= le.x() + 1)
    return no_features(out, "no top edge where a plate meets its wall on both sides of the groove");
  if (folded_) return no_features(out, "a wall's columns show something else (a bead under the wall, or no wall)");
  // (32) between the edges against the line joining them, on the measured profile with
  // the edges as its ends (a dark wall top is the wall's line, not a cut corner).
  const Line2 ref{le, (re - le).normalized()};
  const double slope = (re.y() - le.y()) / (re.x() - le.x());
  const auto u0 = static_cast<int>(std::ceil(le.x())), u1 = static_cast<int>(std::floor(re.x()));
  std::size_t j = 0;
  while (j < m.size && m.u[j] <= le.x()) ++j;
  Vec2 prev = le;
  double area = 0, su = 0, sv = 0, deepest = 0;
  Vec2 deep = le;
  int unseen = 0;
  for (int c = u0; c <= u1; ++c) {
    while (j < m.size && m.u[j] < c) {
      if (m.u[j] < re.x()) prev = {m.u[j], m.v[j]};
      ++j;
    }
    const Vec2 next = j < m.size && m.u[j] < re.x() ? Vec2(m.u[j], m.v[j]) : re;
    const double t = next.x() > prev.x() ? (c - prev.x()) / (next.x() - prev.x()) : 0.0;
    const double yp = prev.y() + t * (next.y() - prev.y());
    unseen += next.x() - prev.x() > kHoleColumns;
    const double yv = le.y() + slope * (c - le.x());
    area += yp - yv;
    su += c * (yp - yv);
    sv += 0.5 * (yp * yp - yv * yv);
    const double d = sign * ref.distance({double(c), yp});
    if (d > deepest) deepest = d, deep = {double(c), yp};
  }
  const int columns = u1 - u0 + 1;
  if (columns <= 0 || std::abs(area) < 1e-9) return no_features(out, "no groove between the top edges");
  if (unseen > kMaxUnseen * columns) return no_features(out, "too much of the groove unseen to weigh its centre");
  PlateFrame plate;
  const auto lp = in.sensor.pixel_to_camera(le), rp = in.sensor.pixel_to_camera(re),
             dp = in.sensor.pixel_to_camera(deep);
  if (!lp || !rp || !dp || !plate_frame(in.sensor, ref, plate))
    return no_features(out, "the groove's rays miss the laser plane");
  const double depth_mm = -plate.height(dp.point), width_mm = (rp.point - lp.point).norm();
  if (depth_mm < kMinDepthMm) return no_features(out, "no depression below the plates' line deep enough for a groove");
  if (width_mm < kMinWidthMm || width_mm > kMaxWidthMm)
    return no_features(out, "the groove's top width is implausible for a multi-pass joint");
  const Vec2 centre(su / area, sv / area);
  const Vec2 foot = ref.foot(centre);
  const double conf =
      std::min(1.0, deepest / (4 * cfg_.border_px)) / (1.0 + main.rms) * (1.0 - double(unseen) / columns);
  add_feature(out, FeatureName::left_edge, le, conf);
  add_feature(out, FeatureName::right_edge, re, conf);
  add_feature(out, FeatureName::centre, foot, conf);
  out.seam.uv = foot;
  measure_groove(in.sensor, {le, deep, deep, re}, ref, m, out);
  out.gap_mm = kNaN;  // a multi-pass groove's root is under the beads
  return true;
}

}  // namespace seamtrack::vision
