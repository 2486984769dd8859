#include "seamtrack/vision/joint_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace seamtrack::vision {

using geometry::Vec2;

namespace {
constexpr int kMinSurfacePoints = 10;    // parallel_beyond: the fewest centres that make a surface
constexpr double kOffSideInliers = 3.0;  // off a line: beyond this many inlier widths
constexpr double kStepShare = 0.5;       // returns_to: a second step, at least this share of the first ...
constexpr double kLevelShare = 0.3;      // ... back to within this share of the step of the first surface
}  // namespace

int far_side(const geometry::SensorModel& sensor, const Line2& line) noexcept {
  const auto a = sensor.pixel_to_camera(line.point), b = sensor.pixel_to_camera(line.point + line.normal());
  if (!a || !b) return 0;
  return b.point.norm() > a.point.norm() ? 1 : -1;
}

double distance_to_stripe(const Polyline& measured, const Vec2& p) noexcept {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < measured.size; ++i)
    best = std::min(best, std::hypot(measured.u[i] - p.x(), measured.v[i] - p.y()));
  return best;
}

double lit_share(const common::ImageView& frame, const Vec2& a, const Vec2& b, double level, double skip) noexcept {
  constexpr int kAcross = 2;
  const double len = (b - a).norm();
  if (len <= 2 * skip) return 0;
  const Vec2 dir = (b - a) / len, across(-dir.y(), dir.x());
  int lit = 0, n = 0;
  for (double t = skip; t <= len - skip; t += 1.0, ++n) {
    bool any = false;
    for (int k = -kAcross; k <= kAcross && !any; ++k) {
      const Vec2 q = a + dir * t + across * k;
      const int c = static_cast<int>(std::lround(q.x())), r = static_cast<int>(std::lround(q.y()));
      any = c >= 0 && c < frame.width && r >= 0 && r < frame.height && frame.at(r, c) >= level;
    }
    lit += any;
  }
  return n ? static_cast<double>(lit) / n : 0;
}

SurfaceCheck::SurfaceCheck(const FeatureSettings& config, int width) : cfg_(config) {
  const auto w = static_cast<std::size_t>(width);
  u_.assign(w, 0);
  v_.assign(w, 0);
  inliers_.assign(w, 0);
}

std::optional<Line2> SurfaceCheck::parallel_beyond(const Polyline& measured, const Line2& side, const Line2& other,
                                                   double from_u, int dir) noexcept {
  const double off = kOffSideInliers * cfg_.ransac_inlier_px;
  std::size_t m = 0;
  for (std::size_t i = 0; i < measured.size && m < u_.size(); ++i) {
    const Vec2 p(measured.u[i], measured.v[i]);
    if (dir * (p.x() - from_u) <= 0 || std::abs(side.distance(p)) <= off) continue;
    u_[m] = p.x(), v_[m] = p.y(), ++m;
  }
  const int need = std::max(cfg_.min_segment_points, kMinSurfacePoints);
  if (static_cast<int>(m) < need) return std::nullopt;
  auto l =
      ransac_line({u_.data(), m}, {v_.data(), m}, cfg_.ransac_inlier_px, cfg_.ransac_iterations, {inliers_.data(), m});
  if (!l || l->inliers < need || angle_between(*l, other) > kParallelRad) return std::nullopt;
  return l;
}

bool SurfaceCheck::returns_to(const Polyline& measured, const Line2& side, const Line2& other, double from_u,
                              int dir) noexcept {
  const double off = kOffSideInliers * cfg_.ransac_inlier_px;
  const double step = std::abs(other.distance(on_line(side, from_u)));
  if (step < 2 * off) return false;  // too small a step to tell a second one from noise
  const auto n = static_cast<int>(measured.size);
  double last_on = from_u;  // where the stripe was last on `side`
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(dir > 0 ? k : n - 1 - k);
    const Vec2 p(measured.u[i], measured.v[i]);
    if (dir * (p.x() - from_u) <= 0) continue;
    const double d = std::abs(side.distance(p));
    if (d <= off) {
      last_on = p.x();
      continue;
    }
    if (d < kStepShare * step) continue;
    // The second step: abrupt (a hole or a wall, not a gradual bend), then a surface
    // parallel to `other` at its level.
    if (std::abs(p.x() - last_on) > step) return false;
    const auto l = parallel_beyond(measured, side, other, p.x() - dir, dir);
    return l && std::abs(other.distance(on_line(*l, p.x()))) <= std::max(off, kLevelShare * step);
  }
  return false;
}

}  // namespace seamtrack::vision
