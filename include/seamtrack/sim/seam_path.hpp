// The seam path as a chain of line and arc segments with height change and twist.
// frame(s) gives the seam frame at arc length s: origin on the seam, x along the
// tangent, y to the left (looking along travel), z up out of the workpiece.
// Cross-sections use (y, z) = (right, up), so "left" features appear left in the image.
// Beyond either end the path continues straight along its end tangent.
#pragma once

#include <optional>
#include <vector>

#include "seamtrack/sim/scene.hpp"

namespace seamtrack::sim {

struct SeamFrame {
  geometry::Vec3 origin = geometry::Vec3::Zero();
  geometry::Vec3 tangent = geometry::Vec3::UnitX();
  geometry::Vec3 left = geometry::Vec3::UnitY();
  geometry::Vec3 up = geometry::Vec3::UnitZ();

  geometry::Vec3 right() const noexcept { return -left; }
  // A cross-section point (y to the right, z up) in the world.
  geometry::Vec3 point(double y, double z) const noexcept { return origin - y * left + z * up; }
  geometry::Pose pose() const noexcept;  // w_T_seam
};

class SeamPath {
public:
  SeamPath() = default;
  explicit SeamPath(const PathSpec& spec);

  double length() const noexcept { return length_; }
  SeamFrame frame(double s) const noexcept;

  // Arc length of the path point nearest to p (ignoring height and twist).
  double nearest(const geometry::Vec3& p) const noexcept;

private:
  struct Knot {  // start of a segment
    double s = 0;
    double x = 0, y = 0, heading = 0;
    double curvature = 0;
    double length = 0;
  };
  std::vector<Knot> knots_;
  geometry::Vec3 start_ = geometry::Vec3::Zero();
  double rise_ = 0, twist_rate_ = 0, length_ = 0;
};

}  // namespace seamtrack::sim
