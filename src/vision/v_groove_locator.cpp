#include "seamtrack/vision/v_groove_locator.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "seamtrack/vision/groove_root.hpp"
#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/joint_measure.hpp"
#include "seamtrack/vision/stripe.hpp"

namespace seamtrack::vision {

using geometry::Vec2;

namespace {
// A scanned root (no edges found) below this refined confidence is refused (real
// frames: a rounded V 0.41; a flat-bottomed valley with no crisp joint 0.15).
constexpr double kMinScannedRootConfidence = 0.25;
// Plausible V, Y and U grooves: 0.5-50 mm deep; each wall 15-100 deg from the line
// joining the top edges (a 100 deg V's walls are 40 deg, a U's near 90).
constexpr GrooveLimits kVGrooveLimits{0.5, 50.0, 15 * kRadPerDegree, 100 * kRadPerDegree};

// Straight walls: at least this share of the centres between the edges and the root
// lie on the walls' lines (V-grooves 0.73-0.99, U-grooves 0.33-0.70 on random scenes;
// wide stripes round the corners).
constexpr double kMinWallShare = 0.75;

// A row cut's window: this far either side of the coarse wall (coarse corners lie a
// few px off the refined ones).
constexpr int kVRowCutHalfPx = 10;
// A row's peak at least this far above B (grey levels).
constexpr float kVRowCutMinAmplitude = 20.0f;
// An open root's read opening under this share of the high-low is read as a closed
// root (seed 1 clean: wrong open reads 0.43-0.56 of it, right ones from 0.66).
constexpr double kVOpenOverStep = 0.6;
// An open root's ends at most this far (mm) off the plates' step (seed 1 clean:
// right reads 0.00-0.13, ends found short 0.28-3.0).
constexpr double kVEndsLevelMm = 0.25;
// A groove fitted with cuts: each corner at least this confident (corner_fit.cpp).
constexpr double kVMinCutCornerConfidence = 0.4;
// Room for the row cuts of both walls beyond one centre per column.
constexpr std::size_t kVRowCutCapacity = 2048;

// The share of centres on the walls (within two RANSAC inlier widths of lines[1] left
// of the apex, lines[2] right of it), corners excluded.
double wall_share(const Polyline& measured, const Line2* lines, double u_left, double u_apex, double u_right,
                  const FeatureSettings& cfg) noexcept {
  const double excl = cfg.corner_exclusion_px;
  int on = 0, all = 0;
  for (std::size_t i = 0; i < measured.size; ++i) {
    const Vec2 p(measured.u[i], measured.v[i]);
    const bool left = p.x() > u_left + excl && p.x() < u_apex - excl;
    if (!left && !(p.x() > u_apex + excl && p.x() < u_right - excl)) continue;
    ++all;
    on += std::abs(lines[left ? 1 : 2].distance(p)) <= 2 * cfg.ransac_inlier_px;
  }
  return all > 0 ? static_cast<double>(on) / all : 0.0;
}

const char* v_groove_fault(GrooveFault f) noexcept {
  switch (f) {
    case GrooveFault::none: return "";
    case GrooveFault::not_below: return "v-groove: the root is not below the groove's edges (a ridge or a flat plate)";
    case GrooveFault::too_deep: return "v-groove: deeper than 50 mm below the groove's edges";
    case GrooveFault::wall_angle: return "v-groove: a wall at an implausible angle to the plates";
  }
  return "";
}

// A closed root whose walls' lines meet at `apex`: with high-low the root faces' step
// lies beside it. In the left plate's frame (3-D), the root faces stand where the
// walls are the mismatch apart (the plates' step: the right edge below the left
// plate); the seam point halfway between the walls there, the ends on them.
bool closed_root(const geometry::SensorModel& sensor, const Line2& left_plate, const Vec2& left_edge, const Vec2& apex,
                 const Vec2& right_edge, Vec2 (&ends)[2], Vec2& seam) noexcept {
  PlateFrame pf;
  const auto le = sensor.pixel_to_camera(left_edge), a = sensor.pixel_to_camera(apex),
             re = sensor.pixel_to_camera(right_edge);
  if (!le || !a || !re || !plate_frame(sensor, left_plate, pf)) return false;
  auto x = [&](const geometry::Vec3& p) { return pf.along.dot(p - pf.origin); };
  const double xa = x(a.point), ha = pf.height(a.point);
  const double sl = (ha - pf.height(le.point)) / (xa - x(le.point)),
               sr = (pf.height(re.point) - ha) / (x(re.point) - xa);
  const double m = -pf.height(re.point);
  const double x0 = std::abs(sl - sr) > 1e-6 ? xa + m / (sl - sr) : xa;
  auto at = [&](double h) { return sensor.camera_to_pixel(pf.origin + pf.along * x0 + pf.up * h); };
  const auto l = at(ha + sl * (x0 - xa)), r = at(ha + sr * (x0 - xa)), mid = at(ha + 0.5 * (sl + sr) * (x0 - xa));
  if (!l || !r || !mid) return false;
  ends[0] = *l, ends[1] = *r, seam = *mid;
  return true;
}

// An open root's two ends: their height difference in the left plate's frame is the
// plates' step (equal root faces), unless a wall's end was found short.
bool ends_level(const geometry::SensorModel& sensor, const Line2& left_plate, const Vec2 (&ends)[2],
                const Vec2& right_edge) noexcept {
  PlateFrame pf;
  const auto l = sensor.pixel_to_camera(ends[0]), r = sensor.pixel_to_camera(ends[1]),
             re = sensor.pixel_to_camera(right_edge);
  if (!l || !r || !re || !plate_frame(sensor, left_plate, pf)) return false;
  return std::abs(pf.height(r.point) - pf.height(l.point) - pf.height(re.point)) <= kVEndsLevelMm;
}

// The groove from coarse left edge, root and right edge: refined as the intersections
// of the four lines between them; the root where the walls end (groove_root.hpp), the
// seam point the middle of the opening between their ends (3-D), the walls'
// intersection when they meet.
bool from_corners(const LocatorInput& in, CornerRefiner& refiner, WallRowCuts& rows, const FeatureSettings& cfg,
                  const std::array<Vec2, 3>& coarse, FrameResult& out) noexcept {
  Corner corners[3];
  Line2 lines[4];
  auto reset = [&] {
    for (int j = 0; j < 3; ++j) corners[j] = Corner{}, corners[j].u = coarse[uz(j)].x(), corners[j].uv = coarse[uz(j)];
  };
  reset();
  // A steep wall too short in columns to fit: fitted again with its row cuts.
  const Polyline* fitted = &in.measured;  // the centres the walls were fitted to
  if (!refiner.refine(in.measured, corners, 3, lines)) {
    reset();
    if (!rows.augment(in, coarse.data(), 3) || !refiner.refine(rows.points(), corners, 3, lines))
      return no_features(out, "v-groove: a groove side is too short to fit");
    fitted = &rows.points();
    // Cuts fit whatever is near the coarse path: the groove's corners must all sit
    // where its lines meet, firmly (seed 1: right reads 0.56-0.90, rounded roots 0.00-0.21).
    for (const Corner& c : corners)
      if (!c.refined || c.confidence < kVMinCutCornerConfidence)
        return no_features(out, "v-groove: a groove side is too short to fit");
  }
  const Vec2 apex = corners[1].uv;
  const double tol = 2 * cfg.ransac_inlier_px, beyond = 2.0 * cfg.corner_exclusion_px;
  Vec2 ends[2] = {apex, apex}, froms[2] = {apex, apex};
  bool meet = true;
  for (int s = 0; s < 2; ++s) {
    const Line2& wall = lines[1 + s];
    const double u_edge = corners[2 * s].uv.x() + (s == 0 ? 1 : -1) * cfg.corner_exclusion_px;
    const auto from = last_on_line(in.measured, wall, u_edge, apex.x() + (s == 0 ? beyond : -beyond), tol);
    if (!from) continue;
    froms[s] = *from;
    const auto e = stripe_end_on_line(in.frame, wall, on_line(wall, u_edge), *from, apex, beyond, in.background);
    if (!e) continue;
    ends[s] = *e;
    if (short_of(wall, on_line(wall, u_edge), apex, *e) > kWallsMeetPx) meet = false;
  }
  // Open only where the stripe shows it: a hole between the walls (the opening, or
  // the high-low step's hidden face); a dim spot on a wall is no opening.
  if (!meet && !hole_between(in.measured, ends[0].x(), ends[1].x())) meet = true;
  // Straight walls: their lines explain the groove's centres (a rounded root's arc does not).
  if (wall_share(*fitted, lines, corners[0].uv.x(), apex.x(), corners[2].uv.x(), cfg) < kMinWallShare)
    return no_features(out, "v-groove: the walls are not straight down to the root (a rounded root)");
  Vec2 seam = apex;
  auto read = [&](bool closed) {
    Vec2 at[2] = {ends[0], ends[1]};
    if (closed) {
      if (!closed_root(in.sensor, lines[0], corners[0].uv, apex, corners[2].uv, at, seam))
        return no_features(out, "v-groove: the root misses the laser plane");
    } else {
      const auto a = in.sensor.pixel_to_camera(at[0]), b = in.sensor.pixel_to_camera(at[1]);
      const auto mid = a && b ? in.sensor.camera_to_pixel(0.5 * (a.point + b.point)) : std::nullopt;
      if (!mid) return no_features(out, "v-groove: the root opening's ends miss the laser plane");
      seam = *mid;
    }
    const GrooveOutline outline{corners[0].uv, at[0], at[1], corners[2].uv};
    const GrooveFault fault = check_groove(in.sensor, outline, seam, kVGrooveLimits);
    if (fault != GrooveFault::none) return no_features(out, v_groove_fault(fault));
    measure_groove(in.sensor, outline, lines[0], in.measured, out);
    return true;
  };
  if (!read(meet)) return false;
  // With high-low the step's hidden face is a hole between the walls too: an opening
  // no wider than the step could hide is read as a closed root.
  if (!meet && out.gap_mm < kVOpenOverStep * std::abs(out.mismatch_mm)) {
    if (!read(true)) return false;
  } else if (!meet && !ends_level(in.sensor, lines[0], ends, corners[2].uv)) {
    return no_features(out,
                       "v-groove: the root opening's ends are not level with the plates (a wall's end found short)");
  }
  if (!plausible_measures(out))
    return no_features(out, "v-groove: a root opening over 3.5 mm or plates more than 2.5 mm apart (not a groove)");
  add_feature(out, FeatureName::left_edge, corners[0].uv, corners[0].confidence);
  add_feature(out, FeatureName::right_edge, corners[2].uv, corners[2].confidence);
  add_feature(out, FeatureName::root, seam, corners[1].confidence);
  out.seam.uv = seam;
  return true;
}

}  // namespace

WallRowCuts::WallRowCuts(const VisionSettings& config, int width)
    : stripe_(config.stripe), excl_(config.features.corner_exclusion_px) {
  const std::size_t cap = static_cast<std::size_t>(width) + kVRowCutCapacity;
  pts_.u.assign(cap, 0);
  pts_.v.assign(cap, 0);
  scratch_.assign(2 * kVRowCutHalfPx + 8, 0);
  column_.assign(2 * kVRowCutHalfPx + 8, 0);
  radius_ = gaussian_kernel(config.preprocess.smooth_sigma, taps_);
}

bool WallRowCuts::augment(const LocatorInput& in, const Vec2* coarse, int count) noexcept {
  const Polyline& m = in.measured;
  std::size_t n = 0;
  for (std::size_t i = 0; i < m.size && n < pts_.u.size(); ++i) pts_.u[n] = m.u[i], pts_.v[n] = m.v[i], ++n;
  const bool crossings = stripe_.centre == StripeCentre::crossings;
  const auto bg = static_cast<float>(in.background);
  bool any = false;
  for (int j = 0; j + 1 < count; ++j) {
    const Vec2 a = coarse[j], b = coarse[j + 1];
    const double du = b.x() - a.x(), dv = b.y() - a.y();
    if (du <= 0) continue;
    any = true;
    // Steep: cut along rows (u across v); else along columns (v across u).
    const bool by_rows = std::abs(dv) > du;
    const double k = by_rows ? du / dv : dv / du;  // across per along
    const double a0 = by_rows ? a.y() : a.x(), b0 = by_rows ? b.y() : b.x();
    const double c0 = by_rows ? a.x() : a.y();
    const int along_max = by_rows ? in.frame.height - 1 : in.frame.width - 1;
    const int across_max = by_rows ? in.frame.width - 1 : in.frame.height - 1;
    // Rows: the far side (+v) of a stripe falling to the right (k > 0) lies at -u.
    const auto skew = static_cast<float>(!by_rows ? stripe_.skew : (k > 0 ? 1.0 / stripe_.skew : stripe_.skew));
    const int r0 = static_cast<int>(std::ceil(std::min(a0, b0))), r1 = static_cast<int>(std::floor(std::max(a0, b0)));
    for (int r = std::max(0, r0); r <= std::min(along_max, r1) && n < pts_.u.size(); ++r) {
      const double ce = c0 + (r - a0) * k;
      const double ue = by_rows ? ce : r;
      // Corners' neighbourhoods are left out of the fits anyway.
      if (ue <= a.x() + excl_ || ue >= b.x() - excl_) continue;
      const int lo = std::max(0, static_cast<int>(std::floor(ce)) - kVRowCutHalfPx),
                hi = std::min(across_max, static_cast<int>(std::ceil(ce)) + kVRowCutHalfPx);
      if (hi - lo < 4) continue;
      const auto len = uz(hi - lo + 1);
      const std::uint8_t* cut = nullptr;
      if (by_rows) {
        cut = in.frame.row(r) + lo;
      } else {
        for (std::size_t i = 0; i < len; ++i) column_[i] = in.frame.at(lo + static_cast<int>(i), r);
        cut = column_.data();
      }
      std::uint8_t peak = 0;
      for (std::size_t i = 0; i < len; ++i) peak = std::max(peak, cut[i]);
      if (static_cast<float>(peak) - bg < kVRowCutMinAmplitude) continue;
      const float thr = bg + 0.3f * (static_cast<float>(peak) - bg);
      const ColumnPeak pk =
          find_column_peak({cut, len}, {cut, len}, thr, bg,
                           static_cast<float>(crossings ? stripe_.crossing_level : stripe_.centroid_level), hi - lo - 2,
                           {taps_, uz(2 * radius_ + 1)}, radius_, {scratch_.data(), len},
                           crossings ? CentreMode::crossings : CentreMode::centroid, skew);
      // A run reaching the window's end is a plate or the other wall, not this wall's cut.
      if (!pk.found || pk.too_wide || pk.upper <= 1.0f || pk.lower >= static_cast<float>(len) - 2.0f) continue;
      const double across = lo + pk.centre;
      pts_.u[n] = by_rows ? across : r, pts_.v[n] = by_rows ? r : across, ++n;
    }
  }
  pts_.size = n;
  return any;
}

VGrooveLocator::VGrooveLocator(const VisionSettings& config, int width)
    : cfg_(config.features),
      refiner_(config.features, width + static_cast<int>(kVRowCutCapacity)),  // room for the row cuts
      rows_(config, width),
      u_groove_(config, width),
      bevel_(config, width) {}

bool VGrooveLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  const CornerCandidates& cs = in.candidates;
  const std::size_t nc = cs.count;
  if (nc == 0) return scanned_root(in, "no turning point in the stripe", out);
  const int root = pick_root(cfg_, cs);
  if (root < 0) return scanned_root(in, "no turning point on the groove side", out);
  const CornerCandidate& rc = cs.items[uz(root)];
  // Edges: the strongest opposite-curvature turning point on each side of the root.
  int left = -1, right = -1;
  // A groove side must leave enough points to fit between its corners.
  const double min_sep = cfg_.min_segment_points + 2.0 * cfg_.corner_exclusion_px;
  for (std::size_t i = 0; i < nc; ++i) {
    const CornerCandidate& cd = cs.items[i];
    if (cd.d2 * rc.d2 >= 0 || std::abs(cd.uv.x() - rc.uv.x()) < min_sep) continue;
    int& side = cd.uv.x() < rc.uv.x() ? left : right;
    if (side < 0 || std::abs(cd.d2) > std::abs(cs.items[uz(side)].d2)) side = static_cast<int>(i);
  }
  // A rounded root (U): its turning points lie where the walls bend into the arc.
  const char* why = "";
  if (left >= 0 && right >= 0) {
    if (from_corners(in, refiner_, rows_, cfg_, {cs.items[uz(left)].uv, rc.uv, cs.items[uz(right)].uv}, out))
      return true;
    const char* v_why = out.reason;
    out.feature_count = 0;
    if (!u_groove_.read(in, out, why)) {
      return no_features(out, v_why);
    }
    out.status = Status::ok, out.reason = "";
    return true;
  }
  if (u_groove_.read(in, out, why) || bevel_.read(in, rc, out, why, true)) return true;
  return scanned_root(in, left < 0 ? "v-groove: no edge left of the root" : "v-groove: no edge right of the root", out);
}

// The root alone, where two straight sides meet in a valley, at their lines'
// intersection (a rounded bottom, an edge outside the frame). Unsure without its
// edges: confidence halved.
bool VGrooveLocator::scanned_root(const LocatorInput& in, const char* why, FrameResult& out) noexcept {
  const int i = scan_groove_root(in);
  if (i < 0) return no_features(out, why);
  // A rounded bottom pulls the best split to one side of it: move the split to the
  // sides' intersection until it settles.
  // One that never settles has no crisp corner (a flat-bottomed valley): refused.
  Vec2 at(in.measured.u[uz(i)], in.measured.v[uz(i)]);
  bool settled = false;
  for (int it = 0; it < 16 && !settled; ++it) {
    Line2 side[2];
    if (two_line_score(cfg_, in.measured, at.x(), side) < kMinTwoLineScore) break;
    const auto x = intersect(side[0], side[1], std::sin(0.03));
    if (!x) break;
    settled = std::abs(x->x() - at.x()) < 1.0;
    at = *x;
  }
  if (!settled) return no_features(out, why);
  Corner corner;
  Line2 lines[2];
  corner.u = at.x(), corner.uv = at;
  if (!refiner_.refine(in.measured, &corner, 1, lines) || !corner.refined ||
      corner.confidence < kMinScannedRootConfidence)
    return no_features(out, why);
  add_feature(out, FeatureName::root, corner.uv, 0.5 * corner.confidence);
  out.seam.uv = corner.uv;
  return true;
}

// A groove root the turning points miss (a rounded bottom is no turning point at the
// second difference's arm): every centre point scored by two_line_score, kept where
// the two sides meet in a valley, i.e. their corner lies farther from the camera than
// the sides' far ends. Returns the best point's index, or -1.
int VGrooveLocator::scan_groove_root(const LocatorInput& in) const noexcept {
  const Polyline& pts = in.measured;
  const double w = kCornerWindowArms * cfg_.d2_step_px;
  // Coarse: the settling in scanned_root() moves the split to the corner anyway.
  const std::size_t stride = static_cast<std::size_t>(std::max(1, cfg_.d2_step_px / 2));
  int best_i = -1;
  double best = kMinTwoLineScore;
  for (std::size_t i = 0; i < pts.size; i += stride) {
    Line2 side[2];
    const double score = two_line_score(cfg_, pts, pts.u[i], side);
    if (score <= best) continue;
    const auto x = intersect(side[0], side[1], std::sin(0.03));
    if (!x) continue;
    const auto c = in.sensor.pixel_to_camera(*x), a = in.sensor.pixel_to_camera(on_line(side[0], pts.u[i] - w)),
               b = in.sensor.pixel_to_camera(on_line(side[1], pts.u[i] + w));
    if (!c || !a || !b || c.point.norm() <= 0.5 * (a.point + b.point).norm()) continue;
    best = score, best_i = static_cast<int>(i);
  }
  return best_i;
}

VGrooveBorderLocator::VGrooveBorderLocator(const VisionSettings& config, int width)
    : cfg_(config.features),
      refiner_(config.features, width + static_cast<int>(kVRowCutCapacity)),
      rows_(config, width) {}

bool VGrooveBorderLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  const CornerCandidates& cs = in.candidates;  // b1, bottom, b2, gravity-centre foot
  return from_corners(in, refiner_, rows_, cfg_, {cs.items[0].uv, cs.items[1].uv, cs.items[2].uv}, out);
}

}  // namespace seamtrack::vision
