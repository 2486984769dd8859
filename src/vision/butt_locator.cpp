#include "seamtrack/vision/butt_locator.hpp"

#include <algorithm>
#include <cmath>

#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/joint_measure.hpp"

namespace seamtrack::vision {

using geometry::Vec2;

namespace {
constexpr double kRiseInliers = 3.0;     // rises_between: nearer than both plates by this many inlier widths
constexpr double kClosedLight = 0.05;    // lit_along_plates: a closed seam's line keeps this share of the light ...
constexpr double kClosedMinGrey = 6.0;   // ... and at least this many grey levels above its surroundings
constexpr int kPeakRows = 2;             // a column's stripe peak: within this many rows of the line
constexpr int kSurroundRows = 6;         // its surroundings: this many rows off the line
constexpr int kReferenceColumns = 9;     // the plate's light: median over this many columns before the end
constexpr int kMaxDarkLinePoints = 8;    // find_dark_line: the dip at most this many centres each side of its deepest
constexpr int kDarkLineAround = 8;       // find_dark_line: the light around it from this many centres each side
constexpr double kMaxGapMm = 6;          // twice the catalogue's widest gap: wider is stripe missing, not a gap
constexpr double kMaxClosedLineMm = 1;   // a closed seam's dark line: at most this wide ...
constexpr double kClosedLitShare = 0.8;  // ... with its faint stripe on the plates' line in this share of it
constexpr double kRivalHole = 0.5;       // another hole at least this share of the gap's width: which is the gap?

// Another hole in the stripe, beside the one between left_end and right_start, at least
// kRivalHole of its width and min_gap_px: a dirt patch or a dropout looks like a gap in
// one frame, and two of them leave no way to tell which one is the joint.
bool rival_hole(const Polyline& m, const FeatureSettings& cfg, int left_end, int right_start) noexcept {
  const double* u = m.u.data();
  const double width = u[uz(right_start)] - u[uz(left_end)];
  const double least = std::max(double(cfg.min_gap_px), kRivalHole * width);
  for (std::size_t i = 1; i < m.size; ++i)
    if (static_cast<int>(i) != right_start && u[i] - u[i - 1] - 1 >= least) return true;
  return false;
}
}  // namespace

ButtLocator::ButtLocator(const VisionSettings& config, int width)
    : cfg_(config.features), pieces_(config.features, width), surfaces_(config.features, width) {}

// A centre between the plates' ends nearer the camera than both plates' lines: a bump
// or a block's top, not a gap.
bool ButtLocator::rises_between(const LocatorInput& in, const StripePieces& p) const noexcept {
  const int far0 = far_side(in.sensor, p.lines[0]), far1 = far_side(in.sensor, p.lines[1]);
  const double rise = kRiseInliers * cfg_.ransac_inlier_px;
  for (std::size_t i = 0; i < in.measured.size; ++i) {
    const Vec2 q(in.measured.u[i], in.measured.v[i]);
    if (q.x() <= p.ends[0].x() || q.x() >= p.ends[1].x()) continue;
    if (far0 * p.lines[0].distance(q) < -rise && far1 * p.lines[1].distance(q) < -rise) return true;
  }
  return false;
}

// Light on the plates' line inside the hole, above its own surroundings (broad glow
// cancels): a closed seam's dark line, not an open gap.
bool ButtLocator::lit_along_plates(const LocatorInput& in, const StripePieces& p) const noexcept {
  const common::ImageView& f = in.frame;
  // A column's peak above its surroundings, where the peak is on the line (a reflection
  // or a spatter streak crossing the hole is not).
  auto peak = [&](int c, double v) {
    const int r0 = static_cast<int>(std::lround(v));
    if (c < 0 || c >= f.width || r0 - kSurroundRows < 0 || r0 + kSurroundRows >= f.height) return 0.0;
    int best = 0, at = r0;
    for (int r = r0 - kPeakRows; r <= r0 + kPeakRows; ++r)
      if (f.at(r, c) > best) best = f.at(r, c), at = r;
    if (std::abs(at - r0) > 1) return 0.0;
    const int around = std::min(f.at(r0 - kSurroundRows, c), f.at(r0 + kSurroundRows, c));
    return static_cast<double>(best - around);
  };
  double ref[kReferenceColumns];
  const int a = static_cast<int>(std::floor(p.ends[0].x()));
  for (int j = 0; j < kReferenceColumns; ++j) ref[j] = peak(a - 2 - j, on_line(p.lines[0], a - 2 - j).y());
  std::nth_element(ref, ref + kReferenceColumns / 2, ref + kReferenceColumns);
  const double need = std::max(kClosedMinGrey, kClosedLight * ref[kReferenceColumns / 2]);
  // The hole's inner columns (its edge columns are half lit anyway); the middle one at least.
  int c0 = static_cast<int>(std::ceil(p.ends[0].x())) + 1, c1 = static_cast<int>(std::floor(p.ends[1].x())) - 1;
  if (c1 < c0) c0 = c1 = static_cast<int>(std::lround(0.5 * (p.ends[0].x() + p.ends[1].x())));
  int lit = 0, n = 0;
  // On each plate's own line up to the hole's middle (a closed seam with high-low steps there).
  const double mid = 0.5 * (p.ends[0].x() + p.ends[1].x());
  for (int c = c0; c <= c1; ++c, ++n) lit += peak(c, on_line(p.lines[c < mid ? 0 : 1], c).y()) >= need;
  return lit >= kClosedLitShare * n;
}

// A closed seam whose dark line leaves no hole in the centres: the deepest dip of the
// stripe's light along its centres, below half the light around it, at most
// kMaxDarkLinePoints wide; the pieces split around it.
bool ButtLocator::find_dark_line(const LocatorInput& in, int& left_end, int& right_start) const noexcept {
  const std::size_t n = in.measured.size;
  if (static_cast<int>(n) < 2 * cfg_.min_segment_points + 1) return false;
  auto light = [&](std::size_t i) {
    const int c = static_cast<int>(std::lround(in.measured.u[i])), r0 = static_cast<int>(std::lround(in.measured.v[i]));
    double best = 0;
    for (int r = std::max(0, r0 - kPeakRows); r <= std::min(in.frame.height - 1, r0 + kPeakRows); ++r)
      best = std::max(best, in.frame.at(r, c) - in.background);
    return best;
  };
  std::size_t dip = 0;
  double lowest = 1e300;
  for (std::size_t i = uz(cfg_.min_segment_points); i + uz(cfg_.min_segment_points) < n; ++i)
    if (const double a = light(i); a < lowest) lowest = a, dip = i;
  // The light around the dip: the median of kDarkLineAround points each side, beyond the line.
  double around[2 * kDarkLineAround];
  int m = 0;
  for (int k = 1; k <= kDarkLineAround; ++k) {
    const auto lo = static_cast<std::ptrdiff_t>(dip) - kMaxDarkLinePoints - k;
    const std::size_t hi = dip + uz(kMaxDarkLinePoints + k);
    if (lo >= 0) around[m++] = light(uz(lo));
    if (hi < n) around[m++] = light(hi);
  }
  if (m < kDarkLineAround) return false;
  std::nth_element(around, around + m / 2, around + m);
  const double half = 0.5 * around[m / 2];
  if (lowest >= half) return false;
  std::size_t a = dip, b = dip;
  while (a > 0 && dip - a < uz(kMaxDarkLinePoints) && light(a - 1) < half) --a;
  while (b + 1 < n && b - dip < uz(kMaxDarkLinePoints) && light(b + 1) < half) ++b;
  if (a == 0 || b + 1 >= n || light(a - 1) < half || light(b + 1) < half) return false;  // wider than a line
  left_end = static_cast<int>(a) - 1, right_start = static_cast<int>(b) + 1;
  return true;
}

bool ButtLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  int le = -1, rs = -1;
  if (!find_break(in.measured, cfg_, kHolesOnly, le, rs) && !find_dark_line(in, le, rs))
    return no_features(out, "butt: no gap in the stripe");
  if (rival_hole(in.measured, cfg_, le, rs))
    return no_features(out, "butt: more than one gap in the stripe (dirt or a dropout beside the joint)");
  StripePieces p;
  if (!pieces_.fit(in, le, rs, false, p, out)) return false;
  Vec2 a = p.ends[0], b = p.ends[1];
  if (b.x() <= a.x()) return no_features(out, "butt: the stripe pieces overlap, no gap");
  // A stripe that fades over a dark, low-reflectance band leaves a long hole
  // with nothing of a joint in it: missing stripe, not a gap.
  if (cfg_.max_gap_px > 0 && b.x() - a.x() > cfg_.max_gap_px)
    return no_features(out, "butt: the stripe is missing over more than max_gap_px (a dim surface, not a gap)");
  if ((p.ends_xyz[1] - p.ends_xyz[0]).norm() > kMaxGapMm)
    return no_features(out, "butt: the pieces beside the hole are too far apart for a gap");
  if (rises_between(in, p)) return no_features(out, "butt: the stripe rises between the plates (not a gap)");
  if (surfaces_.returns_to(in.measured, p.lines[1], p.lines[0], b.x(), +1) ||
      surfaces_.returns_to(in.measured, p.lines[0], p.lines[1], a.x(), -1))
    return no_features(out, "butt: the stripe steps back to the other plate's surface (a raised block, not a butt)");
  // Light running on along the plates' line through the hole: a closed seam's dark line
  // when thin, else a dark band of surface (dirt, oxide): an open gap is dark there.
  const bool closed = lit_along_plates(in, p);
  if (closed && (p.ends_xyz[1] - p.ends_xyz[0]).norm() > kMaxClosedLineMm)
    return no_features(out, "butt: the stripe runs on dimly through the hole (a dark band of surface, not a gap)");
  geometry::Vec3 xa = p.ends_xyz[0], xb = p.ends_xyz[1];
  if (closed) {  // both edges at the dark line's centre
    const double uc = 0.5 * (a.x() + b.x());
    a = on_line(p.lines[0], uc), b = on_line(p.lines[1], uc);
    const auto ha = in.sensor.pixel_to_camera(a), hb = in.sensor.pixel_to_camera(b);
    if (!ha || !hb) return no_features(out, "butt: the seam line does not triangulate");
    xa = ha.point, xb = hb.point;
  }
  add_feature(out, FeatureName::left_edge, a, p.confidence);
  add_feature(out, FeatureName::right_edge, b, p.confidence);
  // The middle of the gap in 3-D (the image midpoint is off by perspective).
  const auto mid = in.sensor.camera_to_pixel(0.5 * (xa + xb));
  out.seam.uv = mid ? *mid : 0.5 * (a + b);
  measure_groove(in.sensor, a, b, p.lines[0], in.measured, out);
  if (closed) out.gap_mm = 0;
  return true;
}

}  // namespace seamtrack::vision
