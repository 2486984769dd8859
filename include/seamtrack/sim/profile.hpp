// The joint cross-section in the seam frame's (y to the right, z up) plane: polylines of
// surface (each segment with its reflectance) plus the joint's feature points.
// Fixed capacity, so building one per frame allocates nothing.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "seamtrack/sim/scene.hpp"

namespace seamtrack::sim {

enum class Feature : std::size_t { left_edge, right_edge, root, centre, centre_foot, count };
inline constexpr std::size_t kFeatureCount = static_cast<std::size_t>(Feature::count);
std::string_view to_string(Feature f) noexcept;

struct ProfileSegment {
  geometry::Vec2 a = geometry::Vec2::Zero(), b = geometry::Vec2::Zero();  // (y, z), mm
  float albedo = 1.0f;
  bool specular = false;    // shiny: groove walls (mirror the stripe), beads, sheared edges
  std::uint16_t piece = 0;  // segments of one piece are connected end to start
};

// What the measurement truth is made of, as cross-section points (y, z): the renderer
// moves them onto the laser plane and measures there (docs/simulator.md, "Measurements").
struct MeasureGeometry {
  bool gap = false, width = false, mismatch = false, area = false;
  bool gap_across = false;    // gap across the reference line (fillet: web end to flange), else along it
  bool mismatch_abs = false;  // lap: the step height, positive whichever side is higher
  geometry::Vec2 ref_a = geometry::Vec2::Zero(), ref_b = geometry::Vec2::Zero();  // reference surface line
  geometry::Vec2 gap_a = geometry::Vec2::Zero(), gap_b = geometry::Vec2::Zero();
  geometry::Vec2 width_a = geometry::Vec2::Zero(), width_b = geometry::Vec2::Zero();
  geometry::Vec2 mismatch_p = geometry::Vec2::Zero();  // the right surface's point below the reference line
  static constexpr std::size_t kMaxArea = 96;
  std::array<geometry::Vec2, kMaxArea> area_poly{};  // closed polygon: top edges, the groove, the opening bridged
  std::size_t area_n = 0;
};

// Measurement truth, mm and mm^2; NaN where the family does not define it.
struct Measures {
  double gap_mm, width_mm, mismatch_mm, area_mm2;
};

struct Profile {
  static constexpr std::size_t kMaxSegments = 160;
  std::array<ProfileSegment, kMaxSegments> segments{};
  std::size_t size = 0;
  std::uint16_t pieces = 0;
  // Feature points in (y, z); centre and centre_foot are found in the image (32).
  std::array<geometry::Vec2, kFeatureCount> feature{};
  std::array<bool, kFeatureCount> has_feature{};
  Feature seam_feature = Feature::root;
  double z_max = 0;  // highest surface point (rays above it are unobstructed)
  MeasureGeometry measure;
  // The points the seam point is built from (bevel ends, top edges, ...): the joint is
  // visible when all of them are on the stripe.
  static constexpr std::size_t kMaxDefining = 4;
  std::array<geometry::Vec2, kMaxDefining> defining{};
  std::size_t n_defining = 0;

  // Appends a connected polyline as a new piece. Returns false when full.
  bool add_piece(const geometry::Vec2* points, std::size_t n, float albedo, bool specular) noexcept;
  // Highest surface z at y (NaN where there is no surface).
  double surface_height(double y) const noexcept;
  // Does the open segment p->q cross any segment other than `skip`?
  bool blocked(const geometry::Vec2& p, const geometry::Vec2& q, std::size_t skip) const noexcept;
};

// The measurement truth with the cross-section points mapped by `to_plane(q, p)` (false:
// q has no image) into a plane with normal `normal`; `up` orients the reference line's normal.
template <class ToPlane>
Measures measure(const MeasureGeometry& m, ToPlane&& to_plane, const geometry::Vec3& normal,
                 const geometry::Vec3& up) noexcept {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Measures out{kNaN, kNaN, kNaN, kNaN};
  geometry::Vec3 a, b, p, q;
  if (!to_plane(m.ref_a, a) || !to_plane(m.ref_b, b) || (b - a).norm() == 0) return out;
  const geometry::Vec3 u = (b - a).normalized();
  geometry::Vec3 n = normal.cross(u).normalized();
  if (n.dot(up) < 0) n = -n;
  auto pair = [&](const geometry::Vec2& from, const geometry::Vec2& to, bool across) {
    if (!to_plane(from, p) || !to_plane(to, q)) return kNaN;
    return across ? std::abs((q - p).dot(n)) : (q - p).dot(u);
  };
  if (m.gap) out.gap_mm = pair(m.gap_a, m.gap_b, m.gap_across);
  if (m.width) out.width_mm = pair(m.width_a, m.width_b, false);
  if (m.mismatch && to_plane(m.mismatch_p, p)) {
    const double h = -(p - a).dot(n);
    out.mismatch_mm = m.mismatch_abs ? std::abs(h) : h;
  }
  if (m.area && m.area_n >= 3) {
    // Vector area about the reference point a: 1/2 sum (p_i - a) x (p_i+1 - a).
    geometry::Vec3 sum = geometry::Vec3::Zero(), first;
    bool ok = to_plane(m.area_poly[0], first);
    p = first;
    for (std::size_t i = 1; i <= m.area_n && ok; ++i) {
      if (i < m.area_n)
        ok = to_plane(m.area_poly[i], q);
      else
        q = first;
      sum += (p - a).cross(q - a);
      p = q;
    }
    if (ok) out.area_mm2 = std::abs(sum.dot(normal.normalized())) / 2;
  }
  return out;
}

// The measurement truth in the cross-section itself.
Measures measure_in_section(const MeasureGeometry& m) noexcept;

// The cross-section at arc length s (gap and mismatch vary along the seam; the
// scrap lies on the seam over its s range).
void build_profile(const JointSpec& joint, const ScrapSpec& scrap, double s, Profile& out) noexcept;

}  // namespace seamtrack::sim
