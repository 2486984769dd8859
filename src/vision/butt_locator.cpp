#include "seamtrack/vision/butt_locator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/joint_measure.hpp"
#include "seamtrack/vision/median.hpp"

namespace seamtrack::vision {

using geometry::Vec2;

namespace {
constexpr double kRiseInliers = 3.0;      // rises_between: nearer than both plates by this many inlier widths
constexpr int kReferenceColumns = 9;      // a plate's light: median over this many columns before its end
constexpr int kMaxDarkLinePoints = 8;     // find_dark_line: the dip at most this many centres each side of its deepest
constexpr int kDarkLineAround = 8;        // find_dark_line: the light around it from this many centres each side
constexpr double kDarkLineShare = 0.58;   // find_dark_line: the dip's light below this share of the light around it,
constexpr double kDarkLineAlone = 1.4;    // ... any other dip's at least this many times the dip's
constexpr double kDarkLineMargin = 0.25;  // ... and this share of the light around it more
constexpr double kMaxGapMm = 6;           // twice the catalogue's widest gap: wider is stripe missing, not a gap
constexpr double kMaxClosedLineMm = 0.8;  // a closed seam's dark line at most this wide (dirt: from 1 mm)
constexpr double kLitShare = 0.03;        // a hole whose band light is at least this share of the plates' is lit
constexpr double kButtFwhmPerSigma = 2.3548;  // a Gaussian's FWHM in sigmas
constexpr double kTailsCover = 0.5;           // lit_through: the ends' tails this much of the hole's middle
constexpr double kNarrowHoleMm = 0.4;         // lit_through: a hole at most this wide with light in its middle
constexpr double kWallRmsPx = 1.5;            // wall_corner: the wall's row peaks this close to a line
constexpr double kWallLight = 0.15;           // ... and at least this share of the plates' peak
constexpr double kLitColumns = 0.6;           // lit_through: in this share of the hole's columns
constexpr double kRivalHole = 0.5;            // another hole at least this share of the gap's width: which is the gap?
constexpr int kWidthSamples = 15;
constexpr int kMaxHoleColumns =
    128;  // hole_light: at most this many columns sampled        // stripe_band: columns sampled for the stripe's width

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

// The stripe's full width at half its peak in column c near row v, px (0: none there).
double fwhm_at(const common::ImageView& f, int c, double v, double background) noexcept {
  constexpr int kReach = 24;
  const int r0 = static_cast<int>(std::lround(v));
  if (c < 0 || c >= f.width || r0 - kReach < 1 || r0 + kReach >= f.height - 1) return 0;
  auto s = [&](int r) { return (f.at(r - 1, c) + 2.0 * f.at(r, c) + f.at(r + 1, c)) / 4 - background; };
  int at = r0;
  for (int r = r0 - 3; r <= r0 + 3; ++r)
    if (s(r) > s(at)) at = r;
  const double half = 0.5 * s(at);
  if (half <= 0) return 0;
  int a = at, b = at;
  while (a > r0 - kReach && s(a - 1) >= half) --a;
  while (b < r0 + kReach && s(b + 1) >= half) ++b;
  return b - a + 1;
}

// The band for the stripe along the measured centres: from its median width.
StripeBand stripe_band(const common::ImageView& f, const Polyline& m, double background) noexcept {
  double w[kWidthSamples];
  int n = 0;
  for (int k = 0; k < kWidthSamples && m.size > 0; ++k) {
    const std::size_t i = uz(k) * (m.size - 1) / (kWidthSamples - 1);
    if (const double x = fwhm_at(f, static_cast<int>(std::lround(m.u[i])), m.v[i], background); x > 0) w[n++] = x;
  }
  StripeBand b;
  if (n == 0) return b;
  const double fwhm = median_in_place(w, n);
  b.half = std::max(1, static_cast<int>(std::lround(0.5 * fwhm)));
  b.off = static_cast<int>(std::ceil(1.5 * fwhm)) + 1;
  b.sigma = fwhm / kButtFwhmPerSigma;
  return b;
}

// A column's light on the stripe's band at row v, less its surroundings' (broad glow and
// the background cancel); NaN off the image.
double band_light(const common::ImageView& f, int c, double v, const StripeBand& b) noexcept {
  const int r0 = static_cast<int>(std::lround(v));
  if (c < 0 || c >= f.width || r0 - b.off - b.half < 0 || r0 + b.off + b.half >= f.height) return kNaN;
  double on = 0, above = 0, below = 0;
  for (int r = r0 - b.half; r <= r0 + b.half; ++r) on += f.at(r, c);
  for (int k = 0; k <= b.half; ++k) above += f.at(r0 - b.off - k, c), below += f.at(r0 + b.off + k, c);
  // The darker side: spatter or a reflection beside the stripe does not dim it.
  return on / (2 * b.half + 1) - std::min(above, below) / (b.half + 1);
}

// A lit gap wall below a plate's end (`end` on `line`, the hole towards dir: +1 +u):
// the stripe leaves the end steeply, away from the camera (far: the rows' direction).
// Row by row beyond the stripe's own band, the brightest column near the end; when
// kWallRows of them lie on a steep line, the plate's edge is where that line meets the
// plate's (the wall's light runs on along the plate's line past the corner and holds
// the half-light end beyond it). nullopt when no wall is seen.
std::optional<Vec2> wall_corner(const common::ImageView& f, const Line2& line, const Vec2& end, int dir, int far,
                                const StripeBand& band, double need) noexcept {
  constexpr int kWallRows = 12, kWallSpan = 24, kWallStartRows = 3;
  double us[kWallSpan], rs[kWallSpan];
  int n = 0;
  const int reach = 2 * band.off;
  const int c0 = static_cast<int>(std::lround(end.x())) - reach, c1 = static_cast<int>(std::lround(end.x())) + reach;
  if (c0 < 1 || c1 >= f.width - 1) return std::nullopt;
  for (int k = 0; k < kWallSpan; ++k) {
    const int r = static_cast<int>(std::lround(end.y())) + far * (band.off + band.half + k);
    if (r < 0 || r >= f.height) break;
    int at = -1;
    double best = need;
    for (int c = c0; c <= c1; ++c)
      if (const double y = (f.at(r, c - 1) + 2.0 * f.at(r, c) + f.at(r, c + 1)) / 4; y > best) best = y, at = c;
    if (at >= 0)
      us[n] = at, rs[n] = r, ++n;
    else if (k < kWallStartRows)
      return std::nullopt;  // the wall starts at the end
  }
  if (n < kWallRows) return std::nullopt;
  // u = a + b r by least squares; steep (|b| < 1) and tight.
  double mr = 0, mu = 0;
  for (int i = 0; i < n; ++i) mr += rs[i], mu += us[i];
  mr /= n, mu /= n;
  double srr = 0, sru = 0;
  for (int i = 0; i < n; ++i) srr += (rs[i] - mr) * (rs[i] - mr), sru += (rs[i] - mr) * (us[i] - mu);
  if (srr <= 0) return std::nullopt;
  const double b = sru / srr, a = mu - b * mr;
  if (std::abs(b) >= 1) return std::nullopt;
  double e2 = 0;
  for (int i = 0; i < n; ++i) e2 += (us[i] - a - b * rs[i]) * (us[i] - a - b * rs[i]);
  if (std::sqrt(e2 / n) > kWallRmsPx) return std::nullopt;
  // Where u = a + b v meets the plate's line v = line at u.
  const Vec2 q0 = on_line(line, end.x()), q1 = on_line(line, end.x() + 1);
  const double slope = q1.y() - q0.y();  // dv/du along the plate
  const double den = 1 - b * slope;
  if (std::abs(den) < 1e-6) return std::nullopt;
  const double u = (a + b * (q0.y() - slope * end.x())) / den;
  // Behind the half-light end (the wall's light holds it beyond the corner), within the
  // stripe's reach of it.
  if (dir * (end.x() - u) < 0 || std::abs(end.x() - u) > band.off) return std::nullopt;
  return on_line(line, u);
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

// Whether the stripe runs on through the hole along the plates' lines (each plate's own
// up to the hole's middle: a closed seam's high-low steps there): in at least
// kLitColumns of the hole's columns clear of the ends' blurred tails (the middle one at
// least), band light of kLitShare of the plates' (their median over kReferenceColumns
// columns before each end) with the column's peak on the line. A closed seam's dark
// line, dirt and a dropout dim the stripe but leave it there; an open gap is dark on
// the line: a lit wall leaves it at once, a backing lies beyond both lines, a wall's
// diffuse glow has no peak on it.
bool ButtLocator::lit_through(const LocatorInput& in, const StripePieces& p, const StripeBand& band,
                              double& centre) const noexcept {
  const common::ImageView& f = in.frame;
  double ref[2 * kReferenceColumns];
  int n = 0;
  const int clear = 2 + 2 * band.half;  // past an end's blur
  const int a = static_cast<int>(std::floor(p.ends[0].x())), z = static_cast<int>(std::ceil(p.ends[1].x()));
  for (int j = 0; j < kReferenceColumns; ++j) {
    const int ca = a - clear - j, cz = z + clear + j;
    if (const double x = band_light(f, ca, on_line(p.lines[0], ca).y(), band); std::isfinite(x)) ref[n++] = x;
    if (const double x = band_light(f, cz, on_line(p.lines[1], cz).y(), band); std::isfinite(x)) ref[n++] = x;
  }
  const double plates = median_in_place(ref, n);
  if (!(plates > 0)) return false;
  const double mid = 0.5 * (p.ends[0].x() + p.ends[1].x());
  int c0 = static_cast<int>(std::ceil(p.ends[0].x())) + 1, c1 = static_cast<int>(std::floor(p.ends[1].x())) - 1;
  if (c1 < c0) c0 = c1 = static_cast<int>(std::lround(mid));
  const int tol = std::max(1, band.half / 2);
  // The ends' blurred tails reach into the hole (the lens blurs an end no wider than the
  // stripe across): the most of them is not light of the hole's own.
  const double sigma = std::max(0.5, band.sigma);
  auto tail = [&](double d) { return 0.5 * std::erfc(d / (sigma * std::sqrt(2.0))); };
  // A hole narrower than the blur, or than kNarrowHoleMm: its middle is mostly the ends'
  // tails, and a closed seam's line cannot be told from an open gap there; closed (the
  // commoner) when its middle has light.
  const int cm = static_cast<int>(std::lround(mid));
  const double middle = band_light(f, cm, on_line(p.lines[cm < mid ? 0 : 1], cm).y(), band) / plates;
  const bool covered = tail(mid - p.ends[0].x()) + tail(p.ends[1].x() - mid) >= kTailsCover ||
                       ((p.ends_xyz[1] - p.ends_xyz[0]).norm() <= kNarrowHoleMm && middle >= kLitShare);
  int lit = 0, cols = 0;
  for (int c = c0; c <= c1; ++c, ++cols) {
    const double v = on_line(p.lines[c < mid ? 0 : 1], c).y();
    const double x = band_light(f, c, v, band);
    const double own = x / plates - tail(c - p.ends[0].x()) - tail(p.ends[1].x() - c);
    if (!(own >= kLitShare)) continue;
    // The column's peak (3 rows smoothed) within the stripe's reach of the line.
    const int r0 = static_cast<int>(std::lround(v));
    int at = r0;
    double best = -1;
    for (int r = r0 - band.off + 1; r <= r0 + band.off - 1; ++r)
      if (const double y = f.at(r - 1, c) + 2.0 * f.at(r, c) + f.at(r + 1, c); y > best) best = y, at = r;
    lit += std::abs(at - r0) <= tol;
  }
  // The dark line's centre, when closed: the columns' u weighted by the light missing
  // there, from half the stripe's width outside the ends.
  double sw = 0, su = 0;
  const int w0 = static_cast<int>(std::floor(p.ends[0].x())) - band.half,
            w1 = static_cast<int>(std::ceil(p.ends[1].x())) + band.half;
  for (int c = w0; c <= w1; ++c) {
    const double x = band_light(f, c, on_line(p.lines[c < mid ? 0 : 1], c).y(), band);
    if (std::isfinite(x) && x < plates) sw += plates - x, su += (plates - x) * c;
  }
  centre = sw > 0 ? su / sw : mid;
  return covered || (cols > 0 && lit >= kLitColumns * cols);
}

// A closed seam whose dark line leaves no hole in the centres: the deepest dip of the
// stripe's band light along its centres, below kDarkLineShare of the light around it,
// at most kMaxDarkLinePoints wide; the pieces split around it.
bool ButtLocator::find_dark_line(const LocatorInput& in, const StripeBand& band, int& left_end, int& right_start,
                                 double& centre, int skip_from, int skip_to) const noexcept {
  const std::size_t n = in.measured.size;
  if (static_cast<int>(n) < 2 * cfg_.min_segment_points + 1) return false;
  auto light = [&](std::size_t i) {
    const double x = band_light(in.frame, static_cast<int>(std::lround(in.measured.u[i])), in.measured.v[i], band);
    return std::isfinite(x) ? x : 0.0;
  };
  std::size_t dip = 0;
  double lowest = 1e300;
  auto skipped = [&](std::size_t i) { return static_cast<int>(i) >= skip_from && static_cast<int>(i) <= skip_to; };
  for (std::size_t i = uz(cfg_.min_segment_points); i + uz(cfg_.min_segment_points) < n; ++i)
    if (const double a = light(i); !skipped(i) && a < lowest) lowest = a, dip = i;
  if (lowest > 1e299) return false;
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
  const double level = median_in_place(around, m);
  if (!(level > 0) || lowest >= kDarkLineShare * level) return false;
  // The line alone stands out of the stripe's own speckled light: the deepest dip
  // elsewhere (beyond twice its reach) is well shallower.
  double other = 1e300;
  for (std::size_t i = uz(cfg_.min_segment_points); i + uz(cfg_.min_segment_points) < n; ++i)
    if (!skipped(i) && (i + 2 * kMaxDarkLinePoints < dip || i > dip + 2 * kMaxDarkLinePoints))
      other = std::min(other, light(i));
  if (other < kDarkLineAlone * lowest || other - lowest < kDarkLineMargin * level) return false;
  // The line: the centres below the level half-way between the dip and its surroundings.
  const double cut = 0.5 * (lowest + level);
  std::size_t a = dip, b = dip;
  while (a > 0 && dip - a < uz(kMaxDarkLinePoints) && light(a - 1) < cut) --a;
  while (b + 1 < n && b - dip < uz(kMaxDarkLinePoints) && light(b + 1) < cut) ++b;
  if (a == 0 || b + 1 >= n || light(a - 1) < cut || light(b + 1) < cut) return false;  // wider than a line
  left_end = static_cast<int>(a) - 1, right_start = static_cast<int>(b) + 1;
  // Its centre: the centres' u weighted by the light missing there.
  double sw = 0, su = 0;
  for (std::size_t i = a; i <= b; ++i) {
    const double w = std::max(0.0, level - light(i));
    sw += w, su += w * in.measured.u[i];
  }
  centre = sw > 0 ? su / sw : in.measured.u[dip];
  return true;
}

// The plates' stripe peak above the background: the median over kReferenceColumns
// columns of each before its end (smoothed 3 rows, within 2 rows of the line).
double ButtLocator::plate_peak(const LocatorInput& in, const StripePieces& p) const noexcept {
  const common::ImageView& f = in.frame;
  double ref[2 * kReferenceColumns];
  int n = 0;
  for (int s = 0; s < 2; ++s)
    for (int j = 0; j < kReferenceColumns; ++j) {
      const int c = static_cast<int>(std::lround(p.ends[s].x())) + (s == 0 ? -4 - j : 4 + j);
      const int r0 = static_cast<int>(std::lround(on_line(p.lines[s], c).y()));
      if (c < 0 || c >= f.width || r0 < 3 || r0 + 3 >= f.height) continue;
      double best = 0;
      for (int r = r0 - 2; r <= r0 + 2; ++r)
        best = std::max(best, (f.at(r - 1, c) + 2.0 * f.at(r, c) + f.at(r + 1, c)) / 4 - in.background);
      ref[n++] = best;
    }
  return n > 0 ? median_in_place(ref, n) : 0.0;
}

bool ButtLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  int le = -1, rs = -1;
  double line_u = 0;
  const StripeBand band = stripe_band(in.frame, in.measured, in.background);
  const bool hole = find_break(in.measured, cfg_, kHolesOnly, le, rs);
  if (!hole && !find_dark_line(in, band, le, rs, line_u, -1, -1)) return no_features(out, "butt: no gap in the stripe");
  // A hole and a closed seam's dark line elsewhere: a dropout or dirt beside the joint,
  // and no telling which one it is.
  if (int l2 = -1, r2 = -1;
      hole && find_dark_line(in, band, l2, r2, line_u, le - 2 * kMaxDarkLinePoints, rs + 2 * kMaxDarkLinePoints))
    return no_features(out, "butt: a hole and a dark line in the stripe (dirt or a dropout beside the joint)");
  if (rival_hole(in.measured, cfg_, le, rs))
    return no_features(out, "butt: more than one gap in the stripe (dirt or a dropout beside the joint)");
  StripePieces p;
  if (!pieces_.fit(in, le, rs, false, p, out)) return false;
  if (!hole) {  // a closed seam's dark line in the centres: both edges at its centre
    // The line is on the surface: the stripe runs straight through it (centres pulled off
    // the plates' lines there are spatter or a reflection over the stripe, not a seam).
    const double tol = 2 * cfg_.ransac_inlier_px;
    for (int i = le - 1; i <= rs + 1; ++i) {
      const Vec2 q(in.measured.u[uz(i)], in.measured.v[uz(i)]);
      if (std::abs(p.lines[0].distance(q)) > tol && std::abs(p.lines[1].distance(q)) > tol)
        return no_features(out, "butt: the stripe leaves the plates' lines at the dark line (not a seam line)");
    }
    // Its centre from the columns' light on the fitted lines, as a hole's (the centres'
    // own light is noisier).
    p.ends[0] = on_line(p.lines[0], in.measured.u[uz(le + 1)]);
    p.ends[1] = on_line(p.lines[1], in.measured.u[uz(rs - 1)]);
    lit_through(in, p, band, line_u);
    p.ends[0] = on_line(p.lines[0], line_u), p.ends[1] = on_line(p.lines[1], line_u);
    const auto ha = in.sensor.pixel_to_camera(p.ends[0]), hb = in.sensor.pixel_to_camera(p.ends[1]);
    if (!ha || !hb) return no_features(out, "butt: the seam line does not triangulate");
    p.ends_xyz[0] = ha.point, p.ends_xyz[1] = hb.point;
  }
  Vec2 a = p.ends[0], b = p.ends[1];
  if (hole && b.x() <= a.x()) return no_features(out, "butt: the stripe pieces overlap, no gap");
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
  const bool closed = !hole || lit_through(in, p, band, line_u);
  if (hole && closed && (p.ends_xyz[1] - p.ends_xyz[0]).norm() > kMaxClosedLineMm)
    return no_features(out, "butt: the stripe runs on dimly through the hole (a dark band of surface, not a gap)");
  if (!closed) {  // a lit wall below an end: the edge at its corner with the plate
    const int far0 = far_side(in.sensor, p.lines[0]), far1 = far_side(in.sensor, p.lines[1]);
    const int rows0 = (p.lines[0].normal().y() * far0) > 0 ? 1 : -1,
              rows1 = (p.lines[1].normal().y() * far1) > 0 ? 1 : -1;
    const double need = in.background + kWallLight * plate_peak(in, p);
    if (const auto e = wall_corner(in.frame, p.lines[0], a, +1, rows0, band, need)) a = *e;
    if (const auto e = wall_corner(in.frame, p.lines[1], b, -1, rows1, band, need)) b = *e;
    const auto ha = in.sensor.pixel_to_camera(a), hb = in.sensor.pixel_to_camera(b);
    if (!ha || !hb) return no_features(out, "butt: the stripe ends do not triangulate");
    p.ends_xyz[0] = ha.point, p.ends_xyz[1] = hb.point;
  }
  geometry::Vec3 xa = p.ends_xyz[0], xb = p.ends_xyz[1];
  if (closed) {  // both edges at the dark line's centre
    a = on_line(p.lines[0], line_u), b = on_line(p.lines[1], line_u);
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
