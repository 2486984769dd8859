#include "seamtrack/sim/seam_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "seamtrack/geometry/pose.hpp"

namespace seamtrack::sim {

using geometry::Vec3;

geometry::Pose SeamFrame::pose() const noexcept {
  geometry::Mat3 r;
  r.col(0) = tangent;
  r.col(1) = left;
  r.col(2) = up;
  return geometry::make_pose(r, origin);
}

SeamPath::SeamPath(const PathSpec& spec) : start_(spec.start), rise_(spec.rise), twist_rate_(spec.twist_rate) {
  double x = spec.start.x(), y = spec.start.y(), h = spec.heading, s = 0;
  for (const auto& seg : spec.segments) {
    knots_.push_back({s, x, y, h, seg.curvature, seg.length});
    if (seg.curvature == 0) {
      x += seg.length * std::cos(h);
      y += seg.length * std::sin(h);
    } else {
      const double r = 1.0 / seg.curvature, h1 = h + seg.length * seg.curvature;
      x += r * (std::sin(h1) - std::sin(h));
      y -= r * (std::cos(h1) - std::cos(h));
      h = h1;
    }
    s += seg.length;
  }
  // A straight run-out past the end, so poses near the end still see plate.
  knots_.push_back({s, x, y, h, 0.0, std::numeric_limits<double>::infinity()});
  length_ = s;
}

SeamFrame SeamPath::frame(double s) const noexcept {
  // Segment holding s (before the start: the first segment's straight run-in).
  std::size_t i = 0;
  while (i + 1 < knots_.size() && s >= knots_[i + 1].s) ++i;
  const Knot& k = knots_[i];
  const double ds = s - k.s;
  double x, y, h;
  if (k.curvature == 0 || ds < 0) {
    x = k.x + ds * std::cos(k.heading);
    y = k.y + ds * std::sin(k.heading);
    h = k.heading;
  } else {
    const double r = 1.0 / k.curvature;
    h = k.heading + ds * k.curvature;
    x = k.x + r * (std::sin(h) - std::sin(k.heading));
    y = k.y - r * (std::cos(h) - std::cos(k.heading));
  }
  SeamFrame f;
  f.origin = Vec3(x, y, start_.z() + rise_ * s);
  f.tangent = Vec3(std::cos(h), std::sin(h), rise_).normalized();
  const Vec3 left = Vec3::UnitZ().cross(f.tangent).normalized();
  const Vec3 up = f.tangent.cross(left);
  const double tw = twist_rate_ * s, c = std::cos(tw), sn = std::sin(tw);
  f.left = c * left + sn * up;
  f.up = -sn * left + c * up;
  return f;
}

double SeamPath::nearest(const Vec3& p) const noexcept {
  double best_s = 0, best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < knots_.size(); ++i) {
    const Knot& k = knots_[i];
    const double dx = p.x() - k.x, dy = p.y() - k.y;
    double ds;
    if (k.curvature == 0) {
      ds = dx * std::cos(k.heading) + dy * std::sin(k.heading);
      if (i > 0) ds = std::max(ds, 0.0);  // the first segment extends backwards
      ds = std::min(ds, k.length);
    } else {
      // Angle of p around the arc centre, measured from the segment start.
      const double r = 1.0 / k.curvature;
      const double cx = k.x - r * std::sin(k.heading), cy = k.y + r * std::cos(k.heading);
      const double a0 = std::atan2(k.y - cy, k.x - cx), a = std::atan2(p.y() - cy, p.x() - cx);
      double da = std::remainder(a - a0, 2 * M_PI);
      if (k.curvature < 0) da = -da;
      ds = std::clamp(da * std::abs(r), 0.0, k.length);
    }
    const Vec3 q = frame(k.s + ds).origin;
    const double d = std::hypot(q.x() - p.x(), q.y() - p.y());
    if (d < best_d) best_d = d, best_s = k.s + ds;
  }
  return best_s;
}

}  // namespace seamtrack::sim
