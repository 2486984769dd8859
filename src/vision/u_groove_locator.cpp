#include "seamtrack/vision/u_groove_locator.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "seamtrack/vision/corner_fit.hpp"
#include "seamtrack/vision/groove_root.hpp"
#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/joint_measure.hpp"

namespace seamtrack::vision {

using geometry::Vec2;
using geometry::Vec3;

namespace {
// Plausible U-grooves: 0.5-50 mm deep; each wall, from its top edge to the root's end,
// 15-100 deg from the line joining the top edges (near vertical walls, a round root).
constexpr GrooveLimits kUGrooveLimits{0.5, 50.0, 15 * kRadPerDegree, 100 * kRadPerDegree};
// A closed root's bottom: the centres within this height (mm) of the deepest one, at
// least kMinBottomPoints of them (a 2 mm radius rises 0.3 mm over +-1.1 mm).
constexpr double kBottomRiseMm = 0.3;
constexpr int kMinBottomPoints = 5;
// ... spanning at least this (mm): a 2 mm radius's spans 2.1 mm; a narrower one is a
// tilted or stepped bottom (high-low), whose deepest point is not the root's middle.
constexpr double kMinBottomMm = 1.5;
// The deepest centre is an opening's end (or on the root face below it): within this
// many centres of it (noise on a flat bottom).
constexpr std::size_t kOpeningNear = 4;
// Centres that give the stripe's direction at an opening's end.
constexpr std::size_t kEndFitPoints = 6;
// An edge refined further than this (in arms) from its turning point is not refined.
constexpr double kMaxEdgeShiftArms = 2.0;

const char* u_groove_fault(GrooveFault f) noexcept {
  switch (f) {
    case GrooveFault::none: return "";
    case GrooveFault::not_below: return "u-groove: the root is not below the groove's edges (a ridge or a flat plate)";
    case GrooveFault::too_deep: return "u-groove: deeper than 50 mm below the groove's edges";
    case GrooveFault::wall_angle: return "u-groove: a wall at an implausible angle to the plates";
  }
  return "";
}

// Least squares h = c + b (x - x0) + a (x - x0)^2 over n points; false when singular.
bool fit_parabola(const double* x, const double* h, std::size_t n, double x0, double& a, double& b,
                  double& c) noexcept {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d q(1, x[k] - x0, (x[k] - x0) * (x[k] - x0));
    m += q * q.transpose();
    r += q * h[k];
  }
  const auto lu = m.fullPivLu();
  if (!lu.isInvertible()) return false;
  const Eigen::Vector3d p = lu.solve(r);
  c = p[0], b = p[1], a = p[2];
  return true;
}

}  // namespace

UGrooveLocator::UGrooveLocator(const VisionSettings& config, int width)
    : cfg_(config.features), inliers_(uz(width), 0), x_(uz(width), 0), h_(uz(width), 0) {}

bool UGrooveLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  const char* why = "";
  return read(in, out, why) || no_features(out, why);
}

bool UGrooveLocator::read(const LocatorInput& in, FrameResult& out, const char*& why) noexcept {
  const double* u = in.measured.u.data();
  const double* v = in.measured.v.data();
  const std::size_t n = in.measured.size;
  const CornerCandidates& cs = in.candidates;
  const Line2& main = cs.main_line;
  const double sign = cs.groove_sign, excl = cfg_.corner_exclusion_px, reach = kCornerWindowArms * cfg_.d2_step_px;
  why = "u-groove: no root below the plates";
  const int rc = pick_root(cfg_, cs);
  if (n < 3 || rc < 0) return false;
  std::size_t kd = 0;
  double deepest = -1e300;
  for (std::size_t i = 0; i < n; ++i)
    if (const double d = sign * main.distance(Vec2(u[i], v[i])); d > deepest) deepest = d, kd = i;
  if (deepest <= 0) return false;
  // Edges: the strongest turning points curving against the root's, either side of the bottom.
  const double min_sep = cfg_.min_segment_points + 2.0 * excl, root_d2 = cs.items[uz(rc)].d2;
  int side[2] = {-1, -1};
  for (std::size_t i = 0; i < cs.count; ++i) {
    const CornerCandidate& cd = cs.items[i];
    if (cd.d2 * root_d2 >= 0 || std::abs(cd.uv.x() - u[kd]) < min_sep) continue;
    int& s = side[cd.uv.x() < u[kd] ? 0 : 1];
    if (s < 0 || std::abs(cd.d2) > std::abs(cs.items[uz(s)].d2)) s = static_cast<int>(i);
  }
  why = "u-groove: no edge either side of the bottom";
  if (side[0] < 0 || side[1] < 0) return false;
  // Points with u in (lo, hi), as an index range (u is sorted).
  auto fit = [&](double lo, double hi) -> std::optional<Line2> {
    const auto i0 = static_cast<std::size_t>(std::upper_bound(u, u + n, lo) - u);
    const auto i1 = static_cast<std::size_t>(std::lower_bound(u, u + n, hi) - u);
    if (i1 <= i0 || static_cast<int>(i1 - i0) < cfg_.min_segment_points) return std::nullopt;
    return ransac_line({u + i0, i1 - i0}, {v + i0, i1 - i0}, cfg_.ransac_inlier_px, cfg_.ransac_iterations,
                       {inliers_.data(), i1 - i0});
  };
  Line2 plate[2];
  std::optional<Line2> wall[2];
  Vec2 edge[2];
  why = "u-groove: a plate beside the groove is too short to fit";
  for (int s = 0; s < 2; ++s) {
    const double eu = cs.items[uz(side[s])].uv.x(), dir = s == 0 ? 1.0 : -1.0;  // towards the bottom
    const auto p = s == 0 ? fit(eu - reach, eu - excl) : fit(eu + excl, eu + reach);
    if (!p) return false;
    plate[s] = *p;
    const double span = std::max<double>(cfg_.min_segment_points + 1, 0.4 * std::abs(u[kd] - eu));
    wall[s] = s == 0 ? fit(eu + excl, eu + excl + span) : fit(eu - excl - span, eu - excl);
    edge[s] = cs.items[uz(side[s])].uv;
    if (!wall[s]) continue;
    const auto x = intersect(plate[s], *wall[s], std::sin(0.03));
    if (x && (*x - edge[s]).norm() <= kMaxEdgeShiftArms * cfg_.d2_step_px && dir * (u[kd] - x->x()) > 0) edge[s] = *x;
  }
  // Rounded: the walls' lines meet well below the stripe (or not at all, parallel).
  why = "u-groove: the walls meet at the stripe (a V-groove), or a wall is too short to fit";
  if (!wall[0] || !wall[1]) return false;
  const auto apex = intersect(*wall[0], *wall[1], std::sin(0.03));
  if (apex && sign * main.distance(*apex) - deepest < kRootReachPx) return false;
  PlateFrame pf;
  why = "u-groove: the root misses the laser plane";
  if (!plate_frame(in.sensor, plate[0], pf)) return false;
  // The centres between the edges in the plate's frame.
  const auto i0 = static_cast<std::size_t>(std::upper_bound(u, u + n, edge[0].x()) - u);
  const auto i1 = static_cast<std::size_t>(std::lower_bound(u, u + n, edge[1].x()) - u);
  if (i1 < i0 + 3) return false;
  std::size_t kmin = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    const auto c = in.sensor.pixel_to_camera(Vec2(u[i], v[i]));
    if (!c) return false;
    x_[i - i0] = pf.along.dot(c.point - pf.origin), h_[i - i0] = pf.height(c.point);
    if (h_[i - i0] < h_[kmin]) kmin = i - i0;
  }
  const std::size_t m = i1 - i0;
  // An opening beside the deepest centre: a hole in the columns, or a jump well beyond
  // its neighbours' steps (a steep wall's centres are far apart too, a highlight's
  // edge shifts them).
  std::size_t open = 0;
  double widest = 0;
  for (std::size_t k = 1; k < m; ++k) {
    // Both ends in the groove's lower half: a hole up to the top is a hidden wall.
    if (k + kOpeningNear < kmin || k > kmin + kOpeningNear + 1) continue;
    if (h_[k] > 0.5 * h_[kmin] || h_[k - 1] > 0.5 * h_[kmin]) continue;
    if (!breaks_at(in.measured, i0 + k)) continue;
    // The nearest to the deepest centre.
    const auto near = [&](std::size_t j) { return j > kmin ? j - 1 - kmin : kmin - j; };
    if (open == 0 || near(k) < near(open)) open = k;
  }
  if (open > 0) widest = (Vec2(u[i0 + open], v[i0 + open]) - Vec2(u[i0 + open - 1], v[i0 + open - 1])).norm();
  Vec2 ends[2], seam;
  if (open > 0) {
    // Each side's end, where the stripe's brightness falls along its last centres' line.
    for (int s = 0; s < 2; ++s) {
      // Its last centres, up to the next hole.
      const std::size_t last = i0 + open - (s == 0 ? 1 : 0);
      std::size_t a = last, b = last + 1;
      while (s == 0 && a > i0 && b - a < kEndFitPoints && u[a] - u[a - 1] <= kMaxStepPx) --a;
      while (s == 1 && b < i1 && b - a < kEndFitPoints && u[b] - u[b - 1] <= kMaxStepPx) ++b;
      ends[s] = Vec2(u[last], v[last]);
      if (b - a < 3) continue;
      const auto l = fit_line({u + a, b - a}, {v + a, b - a});
      if (!l) continue;
      const Vec2 from(u[s == 0 ? a : b - 1], v[s == 0 ? a : b - 1]);
      if (const auto e = stripe_end_on_line(in.frame, *l, from, ends[s], ends[s], widest, in.background)) ends[s] = *e;
    }
    const auto a = in.sensor.pixel_to_camera(ends[0]), b = in.sensor.pixel_to_camera(ends[1]);
    const auto mid = a && b ? in.sensor.camera_to_pixel(0.5 * (a.point + b.point)) : std::nullopt;
    if (!mid) return false;
    seam = *mid;
  } else {
    // Closed: the vertex of a parabola through the bottom's centres.
    std::size_t lo = kmin, hi = kmin;
    while (lo > 0 && h_[lo - 1] <= h_[kmin] + kBottomRiseMm) --lo;
    while (hi + 1 < m && h_[hi + 1] <= h_[kmin] + kBottomRiseMm) ++hi;
    why = "u-groove: the bottom has too few centres";
    if (hi - lo + 1 < static_cast<std::size_t>(kMinBottomPoints) || x_[hi] - x_[lo] < kMinBottomMm) return false;
    // A hole beside it: part of the bottom is not seen (shadowed, or lost by the centre line).
    why = "u-groove: a hole beside the bottom";
    for (std::size_t k = std::max<std::size_t>(lo, 1); k <= std::min(hi + 1, m - 1); ++k)
      if (u[i0 + k] - u[i0 + k - 1] > kMaxStepPx) return false;
    double a = 0, b = 0, c = 0;
    why = "u-groove: the bottom is not rounded";
    if (!fit_parabola(x_.data() + lo, h_.data() + lo, hi - lo + 1, x_[kmin], a, b, c)) return false;
    const double x0 = a > 0 ? -b / (2 * a) : 1e300;
    if (!(x0 >= x_[lo] - x_[kmin] && x0 <= x_[hi] - x_[kmin])) return false;
    const Vec3 bottom = pf.origin + pf.along * (x_[kmin] + x0) + pf.up * (c + b * x0 + a * x0 * x0);
    const auto px = in.sensor.camera_to_pixel(bottom);
    why = "u-groove: the root misses the laser plane";
    if (!px) return false;
    seam = ends[0] = ends[1] = *px;
  }
  const GrooveOutline outline{edge[0], ends[0], ends[1], edge[1]};
  const GrooveFault fault = check_groove(in.sensor, outline, seam, kUGrooveLimits);
  if (fault != GrooveFault::none) {
    why = u_groove_fault(fault);
    return false;
  }
  measure_groove(in.sensor, outline, plate[0], in.measured, out);
  why = "u-groove: a root opening over 3.5 mm or plates more than 2.5 mm apart (not a groove)";
  if (!plausible_measures(out)) return false;
  const double conf = 1.0 / (1.0 + (plate[0].rms + plate[1].rms) / cfg_.ransac_inlier_px);
  add_feature(out, FeatureName::left_edge, edge[0], conf);
  add_feature(out, FeatureName::right_edge, edge[1], conf);
  add_feature(out, FeatureName::root, seam, conf);
  out.seam.uv = seam;
  return true;
}

}  // namespace seamtrack::vision
