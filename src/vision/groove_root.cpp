#include "seamtrack/vision/groove_root.hpp"

#include <algorithm>
#include <cmath>

#include "seamtrack/vision/joint_locator.hpp"

namespace seamtrack::vision {

using geometry::Vec2;

namespace {

// Centres off the wall in a row that end it (one is noise or a glint; near the apex
// the other wall's centres come back onto the line).
constexpr int kOffLinePoints = 2;
// Along-line sampling step; samples of the wall's level.
constexpr double kStepPx = 0.25;
constexpr int kLevelSamples = 9;
constexpr double kLevelFromPx = 20, kLevelToPx = 4;
constexpr double kDarkPx = 2.0;
// Samples averaged along the line (1.25 px): noise, not the edge's position (symmetric).
constexpr int kSmoothSamples = 5;

double bilinear(const common::ImageView& f, const Vec2& p) noexcept {
  const double x = p.x(), y = p.y();
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= f.width || y0 + 1 >= f.height) return 0;
  const double ax = x - x0, ay = y - y0;
  const double top = (1 - ax) * f.at(y0, x0) + ax * f.at(y0, x0 + 1);
  const double bottom = (1 - ax) * f.at(y0 + 1, x0) + ax * f.at(y0 + 1, x0 + 1);
  return (1 - ay) * top + ay * bottom;
}

// The stripe's brightness at p: a 3 px band across the line, above the background.
double band(const common::ImageView& f, const Vec2& p, const Vec2& across, double background) noexcept {
  return bilinear(f, p - across) + bilinear(f, p) + bilinear(f, p + across) - 3 * background;
}

}  // namespace

std::optional<Vec2> last_on_line(const Polyline& measured, const Line2& line, double u_from, double u_to,
                                 double tol_px) noexcept {
  const std::size_t n = measured.size;
  const bool forward = u_to > u_from;
  const double lo = std::min(u_from, u_to), hi = std::max(u_from, u_to);
  std::optional<Vec2> last;
  double last_u = 0;
  int off = 0;
  for (std::size_t k = 0; k < n && off < kOffLinePoints; ++k) {
    const std::size_t i = forward ? k : n - 1 - k;
    const Vec2 p(measured.u[i], measured.v[i]);
    if (p.x() < lo || p.x() > hi) continue;
    // A hole ends the wall too: beyond it, the other wall's centres near the apex.
    if (last && std::abs(p.x() - last_u) > kMaxStepPx) break;
    if (std::abs(line.distance(p)) <= tol_px)
      last = line.foot(p), last_u = p.x(), off = 0;
    else if (last)
      ++off;
  }
  return last;
}

bool breaks_at(const Polyline& measured, std::size_t k) noexcept {
  const std::size_t n = measured.size;
  if (k == 0 || k >= n) return false;
  auto dv = [&](std::size_t j) { return j >= 1 && j < n ? std::abs(measured.v[j] - measured.v[j - 1]) : 0.0; };
  return measured.u[k] - measured.u[k - 1] > kMaxStepPx || dv(k) - std::max(dv(k - 1), dv(k + 1)) > kJumpPx;
}

bool hole_between(const Polyline& measured, double u0, double u1) noexcept {
  const double lo = std::min(u0, u1) - kMaxStepPx, hi = std::max(u0, u1) + kMaxStepPx;
  for (std::size_t i = 1; i < measured.size; ++i)
    if (measured.u[i] > lo && measured.u[i - 1] < hi && breaks_at(measured, i)) return true;
  return false;
}

std::optional<Vec2> stripe_end_on_line(const common::ImageView& f, const Line2& line, const Vec2& wall_from,
                                       const Vec2& from, const Vec2& to, double beyond, double background) noexcept {
  const Vec2 dir = line.dir * (line.along(to) >= line.along(wall_from) ? 1.0 : -1.0);
  const Vec2 across = line.normal();
  const Vec2 w0 = line.foot(wall_from), start = line.foot(from);
  // Smoothed brightness at along-line offset t from start.
  auto at = [&](double t) {
    double sum = 0;
    for (int k = -kSmoothSamples / 2; k <= kSmoothSamples / 2; ++k)
      sum += band(f, start + dir * (t + k * kStepPx), across, background);
    return sum / kSmoothSamples;
  };
  // The level near the end (brightness drifts along a wall), from the wall's part that
  // lies kLevelFromPx..kLevelToPx behind `from`, within the wall.
  const double wall_length = dir.dot(start - w0);
  const double l0 = std::min(kLevelFromPx, wall_length), l1 = std::min(kLevelToPx, 0.5 * wall_length);
  double level[kLevelSamples];
  for (int k = 0; k < kLevelSamples; ++k)
    level[k] = band(f, start - dir * (l1 + (l0 - l1) * k / (kLevelSamples - 1.0)), across, background);
  std::nth_element(level, level + kLevelSamples / 2, level + kLevelSamples);
  const double half = 0.5 * level[kLevelSamples / 2];
  if (half <= 0) return std::nullopt;
  // The last centre on the wall can lie past the fall (the other wall's centres near
  // the apex are on this line too): then walk back to it.
  const bool back = at(0) < half;
  const double step = back ? -kStepPx : kStepPx;
  const double length = back ? wall_length : dir.dot(line.foot(to) - start) + beyond;
  // Forward, the fall must last kDarkPx: a speckle grain or a dirt spot is shorter.
  auto stays_dark = [&](double t) {
    for (double d = kStepPx; d <= kDarkPx; d += kStepPx)
      if (at(t + d) >= half) return false;
    return true;
  };
  double prev = at(0);
  for (int k = 1; k * kStepPx <= length; ++k) {
    const double t = k * step, cur = at(t);
    if ((cur < half) != back && (back || stays_dark(t))) {
      const double frac = (half - prev) / (cur - prev);  // prev and cur straddle half
      return start + dir * (t - step + step * frac);
    }
    prev = cur;
  }
  return std::nullopt;
}

double short_of(const Line2& line, const Vec2& wall_from, const Vec2& apex, const Vec2& p) noexcept {
  const double s = line.along(apex) >= line.along(wall_from) ? 1.0 : -1.0;
  return s * (line.along(apex) - line.along(p));
}

bool plausible_measures(FrameResult& out) noexcept {
  if (!(out.gap_mm > kMaxRootOpeningMm) && !(std::abs(out.mismatch_mm) > kMaxMismatchMm)) return true;
  out.gap_mm = out.width_mm = out.mismatch_mm = out.area_mm2 = kNaN;
  return false;
}

int pick_root(const FeatureSettings& config, const CornerCandidates& cs) noexcept {
  double deepest = 0;
  for (std::size_t i = 0; i < cs.count; ++i) deepest = std::max(deepest, cs.items[i].dev * cs.groove_sign);
  int root = -1;
  double best = 1e300;
  for (std::size_t i = 0; i < cs.count; ++i) {
    const CornerCandidate& cd = cs.items[i];
    const double depth = cd.dev * cs.groove_sign;
    if (depth < 0.5 * deepest) continue;
    const double key = config.desired_uv ? distance_to_desired(config, cd.uv) : -depth;
    if (key < best) best = key, root = static_cast<int>(i);
  }
  return root;
}

GrooveFault check_groove(const geometry::SensorModel& sensor, const GrooveOutline& groove, const Vec2& seam,
                         const GrooveLimits& limits) noexcept {
  const auto le = sensor.pixel_to_camera(groove.left_edge), re = sensor.pixel_to_camera(groove.right_edge),
             rl = sensor.pixel_to_camera(groove.root_left), rr = sensor.pixel_to_camera(groove.root_right),
             s = sensor.pixel_to_camera(seam);
  if (!le || !re || !rl || !rr || !s) return GrooveFault::not_below;
  const geometry::Vec3 along = (re.point - le.point).normalized();
  geometry::Vec3 up = sensor.plane().normal().normalized().cross(along);
  if (up.dot(-le.point) < 0) up = -up;  // towards the camera, at the origin
  const double depth = -up.dot(s.point - le.point);
  if (!(depth >= limits.min_depth_mm)) return GrooveFault::not_below;
  if (depth > limits.max_depth_mm) return GrooveFault::too_deep;
  // Each wall falls from its edge towards the groove's middle.
  const geometry::Vec3 wl = rl.point - le.point, wr = rr.point - re.point;
  const double al = std::atan2(-up.dot(wl), along.dot(wl)), ar = std::atan2(-up.dot(wr), -along.dot(wr));
  for (const double a : {al, ar})
    if (!(a >= limits.min_wall_rad && a <= limits.max_wall_rad)) return GrooveFault::wall_angle;
  return GrooveFault::none;
}

}  // namespace seamtrack::vision
