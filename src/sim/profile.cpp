#include "seamtrack/sim/profile.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

namespace seamtrack::sim {

using geometry::Vec2;

std::string_view to_string(Feature f) noexcept {
  switch (f) {
    case Feature::left_edge: return "left_edge";
    case Feature::right_edge: return "right_edge";
    case Feature::root: return "root";
    case Feature::centre: return "centre";
    case Feature::centre_foot: return "centre_foot";
    case Feature::count: break;
  }
  return "unknown";
}

bool Profile::add_piece(const Vec2* p, std::size_t n, float albedo, bool specular) noexcept {
  if (n < 2 || size + n - 1 > kMaxSegments) return false;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    segments[size++] = {p[i], p[i + 1], albedo, specular, pieces};
    z_max = std::max({z_max, p[i].y(), p[i + 1].y()});
  }
  ++pieces;
  return true;
}

double Profile::surface_height(double y) const noexcept {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < size; ++i) {
    const auto& s = segments[i];
    const double lo = std::min(s.a.x(), s.b.x()), hi = std::max(s.a.x(), s.b.x());
    if (y < lo || y > hi || hi == lo) continue;
    const double z = s.a.y() + (s.b.y() - s.a.y()) * (y - s.a.x()) / (s.b.x() - s.a.x());
    if (!(z <= best)) best = z;
  }
  return best;
}

static double cross(const Vec2& a, const Vec2& b) noexcept { return a.x() * b.y() - a.y() * b.x(); }

bool Profile::blocked(const Vec2& p, const Vec2& q, std::size_t skip) const noexcept {
  const Vec2 d = q - p;
  const double ylo = std::min(p.x(), q.x()), yhi = std::max(p.x(), q.x());
  const double zlo = std::min(p.y(), q.y());
  for (std::size_t i = 0; i < size; ++i) {
    if (i == skip) continue;
    const auto& s = segments[i];
    if (std::max(s.a.x(), s.b.x()) < ylo || std::min(s.a.x(), s.b.x()) > yhi) continue;
    if (std::max(s.a.y(), s.b.y()) < zlo) continue;
    const Vec2 e = s.b - s.a;
    const double den = cross(d, e);
    if (den == 0) continue;
    const Vec2 w = s.a - p;
    const double t = cross(w, e) / den, u = cross(w, d) / den;
    // Strictly inside the ray (the end points are the surface point and the eye).
    if (t > 1e-9 && t < 1 - 1e-9 && u >= 0 && u <= 1) return true;
  }
  return false;
}

Measures measure_in_section(const MeasureGeometry& m) noexcept {
  const auto same = [](const Vec2& q, geometry::Vec3& p) {
    p = {q.x(), q.y(), 0};
    return true;
  };
  return measure(m, same, geometry::Vec3::UnitZ(), geometry::Vec3::UnitY());
}

namespace {

constexpr double kReach = 10.0;  // mm: a second point on a reference line, near the joint

void set(Profile& out, Feature f, const Vec2& p) noexcept {
  out.feature[std::size_t(f)] = p;
  out.has_feature[std::size_t(f)] = true;
}

// The points the seam point is built from (the joint is visible when all are on the stripe).
void defining(Profile& out, std::initializer_list<Vec2> pts) noexcept {
  out.n_defining = 0;
  for (const Vec2& p : pts)
    if (out.n_defining < out.defining.size()) out.defining[out.n_defining++] = p;
}

// A polyline without repeated points (a zero-length segment has no normal).
struct Points {
  std::array<Vec2, 2 * MeasureGeometry::kMaxArea> p{};
  std::size_t n = 0;
  Points& operator<<(const Vec2& q) noexcept {
    if (n < p.size() && (n == 0 || (q - p[n - 1]).squaredNorm() > 1e-18)) p[n++] = q;
    return *this;
  }
};

void add(Profile& out, const Points& pts, float albedo, bool specular) noexcept {
  out.add_piece(pts.p.data(), pts.n, albedo, specular);
}

void area_polygon(MeasureGeometry& m, const Points& pts) noexcept {
  m.area = true;
  m.area_n = std::min(pts.n, m.area_poly.size());
  std::copy_n(pts.p.begin(), m.area_n, m.area_poly.begin());
}

// Grooves: the left plate's top as reference, the opening between the bevel ends, the
// width between the top edges, the right edge for high-low.
void groove_measures(MeasureGeometry& m, const Vec2& le, const Vec2& re, const Vec2& gap_a,
                     const Vec2& gap_b) noexcept {
  m.ref_a = le - Vec2(kReach, 0);
  m.ref_b = le;
  m.gap = m.width = m.mismatch = true;
  m.gap_a = gap_a;
  m.gap_b = gap_b;
  m.width_a = le;
  m.width_b = re;
  m.mismatch_p = re;
}

// A V (walls at half the included angle from the vertical) from the left edge down
// to the root and up to the right edge, with root gap and root face; plates either side.
void v_groove(const JointSpec& j, double gap, double mismatch, Profile& out) noexcept {
  const double h = j.included_angle / 2, t = std::tan(h);
  const double wall = j.depth - j.root_face;  // height of the bevel
  const double g = gap / 2;
  const Vec2 le(-g - wall * t, 0), lr(-g, -wall), lf(-g, -j.depth);
  const Vec2 rf(g, -j.depth - mismatch), rr(g, -wall - mismatch), re(g + wall * t, -mismatch);
  const float dull = 1.0f;
  if (gap > 0) {
    const Vec2 left[] = {{-j.half_width, 0}, le, lr, lf};
    const Vec2 right[] = {rf, rr, re, {j.half_width, -mismatch}};
    out.add_piece(left, 2, dull, false);
    out.add_piece(left + 1, 3, dull, true);
    out.add_piece(right, 3, dull, true);
    out.add_piece(right + 2, 2, dull, false);
  } else {
    // No gap: the root faces touch; draw one connected V (with a root-face step for mismatch).
    const Vec2 left[] = {{-j.half_width, 0}, le};
    const Vec2 groove[] = {le, lr, rr, re};
    const Vec2 right[] = {re, {j.half_width, -mismatch}};
    out.add_piece(left, 2, dull, false);
    out.add_piece(groove, 4, dull, true);
    out.add_piece(right, 2, dull, false);
  }
  set(out, Feature::left_edge, le);
  set(out, Feature::right_edge, re);
  set(out, Feature::root, Vec2(0, -wall - mismatch / 2));  // between the bevel ends
  groove_measures(out.measure, le, re, lr, rr);
  defining(out, {lr, rr});
  Points poly;
  poly << le << lr << rr << re;
  area_polygon(out.measure, poly);
}

// A single bevel: one plate bevelled down to its root face, the other cut square.
void bevel(const JointSpec& j, double gap, double mismatch, Profile& out) noexcept {
  const double t = std::tan(j.bevel_angle), wall = j.depth - j.root_face, g = gap / 2, w = j.half_width;
  Vec2 le, re, bevel_end, square_at;  // the square face at the bevel end's depth
  Points left, lwall, rwall, right;
  left << Vec2(-w, 0);
  right << Vec2(w, -mismatch);
  if (j.square_side == Side::right) {
    le = {-g - wall * t, 0};
    re = {g, -mismatch};
    bevel_end = {-g, -wall};
    square_at = {g, -wall};
    lwall << le << bevel_end << Vec2(-g, -j.depth);
    rwall << Vec2(g, -j.depth - mismatch) << re;
  } else {
    le = {-g, 0};
    re = {g + wall * t, -mismatch};
    bevel_end = {g, -wall - mismatch};
    square_at = {-g, -wall - mismatch};
    lwall << le << Vec2(-g, -j.depth);
    rwall << Vec2(g, -j.depth - mismatch) << bevel_end << re;
  }
  left << le;
  Points right_top;
  right_top << re << Vec2(w, -mismatch);
  if (gap > 0) {
    add(out, left, 1.0f, false);
    add(out, lwall, 1.0f, true);
    add(out, rwall, 1.0f, true);
  } else {
    // Closed: down the bevel to its end, along the square face (edge-on) to the top.
    Points groove;
    groove << le << bevel_end << re;
    add(out, left, 1.0f, false);
    add(out, groove, 1.0f, true);
  }
  add(out, right_top, 1.0f, false);
  set(out, Feature::left_edge, le);
  set(out, Feature::right_edge, re);
  set(out, Feature::root, (bevel_end + square_at) / 2);
  defining(out, {bevel_end, j.square_side == Side::right ? re : le});  // the square face from its top edge
  const bool right_square = j.square_side == Side::right;
  groove_measures(out.measure, le, re, right_square ? bevel_end : square_at, right_square ? square_at : bevel_end);
  Points poly;
  poly << le << (right_square ? bevel_end : square_at) << (right_square ? square_at : bevel_end) << re;
  area_polygon(out.measure, poly);
}

// A U (J on both plates): above the root face an arc of root_radius, tangent to walls at
// wall_angle from the vertical; the arc ends at the root face's top, the seam depth.
void u_groove(const JointSpec& j, double gap, double mismatch, Profile& out) noexcept {
  constexpr int kArc = 32;
  const double r = j.root_radius, b = j.wall_angle, g = gap / 2, w = j.half_width;
  const double zr = -(j.depth - j.root_face);
  const Vec2 cl(-g, zr + r), cr(g, zr + r - mismatch);
  const Vec2 tl = cl + r * Vec2(-std::cos(b), -std::sin(b)), tr = cr + r * Vec2(std::cos(b), -std::sin(b));
  const Vec2 le(tl.x() + tl.y() * std::tan(b), 0), re(tr.x() + (-mismatch - tr.y()) * std::tan(b), -mismatch);
  const Vec2 bl(-g, zr), br(g, zr - mismatch);
  Points lwall, rwall, groove;
  lwall << le << tl;
  for (int k = 1; k < kArc; ++k) {
    const double a = M_PI + b + (M_PI / 2 - b) * k / kArc;
    lwall << cl + r * Vec2(std::cos(a), std::sin(a));
  }
  lwall << bl;
  rwall << br;
  for (int k = 1; k < kArc; ++k) {
    const double a = 1.5 * M_PI + (M_PI / 2 - b) * k / kArc;
    rwall << cr + r * Vec2(std::cos(a), std::sin(a));
  }
  rwall << tr << re;
  Points left, right;
  left << Vec2(-w, 0) << le;
  right << re << Vec2(w, -mismatch);
  add(out, left, 1.0f, false);
  if (gap > 0) {
    Points lw = lwall, rw;
    lw << Vec2(-g, -j.depth);
    rw << Vec2(g, -j.depth - mismatch);
    for (std::size_t i = 0; i < rwall.n; ++i) rw << rwall.p[i];
    add(out, lw, 1.0f, true);
    add(out, rw, 1.0f, true);
  } else {
    groove = lwall;
    for (std::size_t i = 0; i < rwall.n; ++i) groove << rwall.p[i];
    add(out, groove, 1.0f, true);
  }
  add(out, right, 1.0f, false);
  set(out, Feature::left_edge, le);
  set(out, Feature::right_edge, re);
  set(out, Feature::root, (bl + br) / 2);
  groove_measures(out.measure, le, re, bl, br);
  defining(out, {bl, br});
  Points poly = lwall;
  for (std::size_t i = 0; i < rwall.n; ++i) poly << rwall.p[i];
  area_polygon(out.measure, poly);
}

// Beads filling a V to bead_fill above the root: count arcs side by side, each
// bulging by bead_crown. Replaces the groove piece below the fill level.
void multi_pass(const JointSpec& j, double gap, double mismatch, Profile& out) noexcept {
  const double h = j.included_angle / 2, t = std::tan(h);
  const double wall = j.depth - j.root_face, g = gap / 2;
  const double zf = -wall + j.bead_fill;  // fill level (left side)
  const Vec2 le(-g - wall * t, 0), re(g + wall * t, -mismatch);
  const Vec2 bl(-g - j.bead_fill * t, zf), br(g + j.bead_fill * t, zf - mismatch);
  const Vec2 left[] = {{-j.half_width, 0}, le, bl};
  out.add_piece(left, 3, 1.0f, true);
  Vec2 pts[Profile::kMaxSegments / 2];
  std::size_t n = 0;
  const int k = std::max(1, j.bead_count);
  const int per_bead = std::max(4, 48 / k);
  for (int b = 0; b < k; ++b) {
    const Vec2 a = bl + (br - bl) * (double(b) / k), c = bl + (br - bl) * (double(b + 1) / k);
    const double half = (c - a).norm() / 2;
    const Vec2 dir = (c - a) / (2 * half), nrm(-dir.y(), dir.x());
    for (int i = (b == 0 ? 0 : 1); i <= per_bead; ++i) {
      const double x = -1 + 2.0 * i / per_bead;
      // Circular arc through a, c with sagitta crown (parabola-free: exact circle).
      const double r = (half * half + j.bead_crown * j.bead_crown) / (2 * j.bead_crown);
      const double xx = x * half, yy = std::sqrt(std::max(0.0, r * r - xx * xx)) - (r - j.bead_crown);
      pts[n++] = (a + c) / 2 + xx * dir + yy * nrm;
    }
  }
  out.add_piece(pts, n, 0.9f, true);
  const Vec2 right[] = {br, re, {j.half_width, -mismatch}};
  out.add_piece(right, 3, 1.0f, true);
  // The plate tops are matt, only the walls and beads mirror.
  out.segments[0].specular = false;
  out.segments[out.size - 1].specular = false;
  set(out, Feature::left_edge, le);
  set(out, Feature::right_edge, re);
  set(out, Feature::root, Vec2(0, -wall - mismatch / 2));
  set(out, Feature::centre, Vec2::Zero());
  set(out, Feature::centre_foot, Vec2::Zero());
  out.seam_feature = Feature::centre_foot;
  defining(out, {le, re});
  auto& m = out.measure;
  m.ref_a = le - Vec2(kReach, 0);
  m.ref_b = le;
  m.width = true;
  m.width_a = le;
  m.width_b = re;
  Points poly;
  poly << le << bl;
  for (std::size_t i = 0; i < n; ++i) poly << pts[i];
  poly << br << re;
  area_polygon(m, poly);
}

void butt(const JointSpec& j, double gap, double mm, Profile& out) noexcept {
  const double g = gap / 2, t = j.thickness, w = j.half_width;
  if (gap > 0) {
    const Vec2 left[] = {{-w, 0}, {-g, 0}, {-g, -t}};
    const Vec2 right[] = {{g, -t - mm}, {g, -mm}, {w, -mm}};
    out.add_piece(left, 3, 1.0f, false);
    out.add_piece(right, 3, 1.0f, false);
    if (j.backing) {  // a backing bar under the plates, seen through the gap
      const double zb = -t - std::max(0.0, mm);
      const Vec2 bar[] = {{-g, zb}, {g, zb}};
      out.add_piece(bar, 2, 1.0f, false);
    }
  } else {
    // Closed: the plates touch; the joint line is a thin dark strip (oxide, a hairline).
    const double lw = j.seam_line_width / 2;
    Points pts;
    pts << Vec2(-w, 0) << Vec2(-lw, 0) << Vec2(0, 0) << Vec2(0, -mm) << Vec2(lw, -mm) << Vec2(w, -mm);
    const std::size_t first = out.size;
    add(out, pts, 1.0f, false);
    for (std::size_t i = first; i < out.size; ++i) {
      auto& s = out.segments[i];
      if (std::abs(s.a.x()) <= lw + 1e-9 && std::abs(s.b.x()) <= lw + 1e-9 && lw > 0)
        s.albedo = float(j.seam_line_albedo);
    }
  }
  set(out, Feature::left_edge, {-g, 0});
  set(out, Feature::right_edge, {g, -mm});
  set(out, Feature::root, {0, -mm / 2});  // mid-point of the edges: what the torch aims at
  defining(out, {{-g, 0}, {g, -mm}});
  auto& m = out.measure;
  m.ref_a = {-g - kReach, 0};
  m.ref_b = {-g, 0};
  m.gap = m.mismatch = true;
  m.gap_a = {-g, 0};
  m.gap_b = {g, -mm};
  m.mismatch_p = {g, -mm};
}

// Mirrors (y -> -y, so the piece runs left to right again) and turns a point list.
Points transformed(const Points& in, bool mirror, double rotation) noexcept {
  Points out;
  const double c = std::cos(rotation), s = std::sin(rotation);
  for (std::size_t i = 0; i < in.n; ++i) {
    Vec2 p = in.p[mirror ? in.n - 1 - i : i];
    if (mirror) p.x() = -p.x();
    out << Vec2(c * p.x() - s * p.y(), s * p.x() + c * p.y());
  }
  return out;
}

Vec2 transformed(Vec2 p, bool mirror, double rotation) noexcept {
  if (mirror) p.x() = -p.x();
  const double c = std::cos(rotation), s = std::sin(rotation);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

// The upper plate on the left (mirrored for the right), its edge face standing on the
// lower plate at y = 0: square, sheared (top set back) or with a rounded top corner.
void lap(const JointSpec& j, Profile& out) noexcept {
  constexpr int kArc = 12;
  const double t = j.thickness, w = j.half_width;
  const bool mirror = j.upper_side == Side::right;
  Points pts;
  Vec2 top(0, t);  // the upper plate's top edge (the feature)
  pts << Vec2(-w, t);
  switch (j.edge) {
    case LapEdge::square: pts << top; break;
    case LapEdge::sheared:
      top = Vec2(-t * std::tan(j.edge_angle), t);
      pts << top;
      break;
    case LapEdge::rounded: {
      const double r = j.edge_radius;
      const Vec2 c(-r, t - r);
      for (int k = 0; k <= kArc; ++k) {
        const double a = M_PI / 2 * (1 - double(k) / kArc);
        pts << c + r * Vec2(std::cos(a), std::sin(a));
      }
      top = c + r * Vec2(M_SQRT1_2, M_SQRT1_2);
      break;
    }
  }
  pts << Vec2(0, 0) << Vec2(w, 0);
  const std::size_t first = out.size;
  add(out, transformed(pts, mirror, 0), 1.0f, false);
  for (std::size_t i = first; i < out.size; ++i)  // the edge face (and its rounding) is shiny
    out.segments[i].specular = out.segments[i].a.y() != out.segments[i].b.y();
  set(out, mirror ? Feature::right_edge : Feature::left_edge, transformed(top, mirror, 0));
  set(out, Feature::root, {0, 0});
  defining(out, {transformed(top, mirror, 0), {0, 0}});
  auto& m = out.measure;  // the step height above the lower plate
  m.ref_a = transformed(Vec2(0, 0), mirror, 0);
  m.ref_b = transformed(Vec2(kReach, 0), mirror, 0);
  if (mirror) std::swap(m.ref_a, m.ref_b);
  m.mismatch = m.mismatch_abs = true;
  m.mismatch_p = transformed(Vec2(0, t), mirror, 0);
}

// Fillet / T: the web (left, mirrored for the right) and the flange meet at the root,
// the included angle bisected by the sensor's up axis unless the joint is turned. With a
// root gap the web's end stands off the flange; the root stays where the web face's line
// meets the flange.
void fillet(const JointSpec& j, double gap, Profile& out) noexcept {
  const double h = j.included_angle / 2, l = j.half_width / std::max(std::sin(h), 0.2);
  const Vec2 dw(-std::sin(h), std::cos(h)), df(std::sin(h), std::cos(h));
  const bool mirror = j.web_side == Side::right;
  const double rot = j.rotation;
  if (gap <= 0) {
    Points pts;
    pts << l * dw << Vec2(0, 0) << l * df;
    add(out, transformed(pts, mirror, rot), 1.0f, true);
  } else {
    const Vec2 p = dw * (gap / std::sin(j.included_angle)), back = -j.thickness * df;
    Points web, flange;
    web << p + l * dw << p << p + back << p + back + l * dw;  // face, end (parallel to the flange), back
    flange << back << Vec2(0, 0) << l * df;
    add(out, transformed(web, mirror, rot), 1.0f, true);
    add(out, transformed(flange, mirror, rot), 1.0f, true);
  }
  set(out, Feature::root, {0, 0});
  auto& m = out.measure;
  m.ref_a = Vec2(0, 0);
  m.ref_b = transformed(kReach * df, mirror, rot);
  m.gap = m.gap_across = true;
  m.gap_a = Vec2(0, 0);
  m.gap_b = transformed(dw * (gap / std::sin(j.included_angle)), mirror, rot);
  defining(out, {Vec2(0, 0), m.gap_b});  // the flange at the root, the web face's end
}

// Outside corner: two plate surfaces falling away from the apex (convex towards the sensor).
void outside_corner(const JointSpec& j, Profile& out) noexcept {
  const double h = j.included_angle / 2, l = j.half_width / std::max(std::sin(h), 0.2);
  Points pts;
  pts << l * Vec2(-std::sin(h), -std::cos(h)) << Vec2(0, 0) << l * Vec2(std::sin(h), -std::cos(h));
  add(out, transformed(pts, false, j.rotation), 1.0f, false);
  set(out, Feature::root, {0, 0});
  defining(out, {Vec2(0, 0)});
}

}  // namespace

void build_profile(const JointSpec& j, const ScrapSpec& scrap, double s, Profile& out) noexcept {
  out.size = 0;
  out.pieces = 0;
  out.z_max = -std::numeric_limits<double>::infinity();
  out.has_feature.fill(false);
  out.seam_feature = Feature::root;
  out.measure = MeasureGeometry{};
  out.n_defining = 0;
  const double gap = std::max(0.0, (j.type == JointType::butt ? j.gap : j.root_gap) + j.gap_rate * s);
  const double mm = j.mismatch + j.mismatch_rate * s;
  const double w = j.half_width;
  switch (j.type) {
    case JointType::v_groove: v_groove(j, gap, mm, out); break;
    case JointType::bevel: bevel(j, gap, mm, out); break;
    case JointType::u_groove: u_groove(j, gap, mm, out); break;
    case JointType::multi_pass: multi_pass(j, gap, mm, out); break;
    case JointType::butt: butt(j, gap, mm, out); break;
    case JointType::lap: lap(j, out); break;
    case JointType::fillet: fillet(j, gap, out); break;
    case JointType::outside_corner: outside_corner(j, out); break;
    case JointType::flat: {
      const Vec2 pts[] = {{-w, 0}, {w, 0}};
      out.add_piece(pts, 2, 1.0f, false);
      set(out, Feature::root, {0, 0});  // the seam line drawn on the plate
      defining(out, {Vec2(0, 0)});
      break;
    }
    case JointType::step: {
      const double b = j.width / 2, hh = j.height;
      const Vec2 pts[] = {{-w, 0}, {-b, 0}, {-b, hh}, {b, hh}, {b, 0}, {w, 0}};
      out.add_piece(pts, 6, 1.0f, false);
      set(out, Feature::left_edge, {-b, hh});
      set(out, Feature::right_edge, {b, hh});
      set(out, Feature::root, {0, hh});  // the middle of the block top
      defining(out, {{-b, hh}, {b, hh}});
      break;
    }
  }
  if (scrap.enabled && s >= scrap.at && s <= scrap.at + scrap.length) {
    const double y0 = scrap.lateral - scrap.width / 2, y1 = scrap.lateral + scrap.width / 2;
    double base = out.surface_height(scrap.lateral);
    if (!std::isfinite(base)) base = 0;
    // Walls reach below the surface it lies on, so no light leaks underneath.
    const Vec2 pts[] = {{y0, base - 3}, {y0, base + scrap.height}, {y1, base + scrap.height}, {y1, base - 3}};
    out.add_piece(pts, 4, 0.6f, false);
  }
}

}  // namespace seamtrack::sim
