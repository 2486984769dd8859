// The joint catalogue's truth: feature points and measurements of every family against
// geometry worked out by hand here (not by the profile code), in the nominal view and
// with the laser plane crossing the seam obliquely.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "seamtrack/geometry/pose.hpp"
#include "sim_test_util.hpp"

using namespace seamtrack;
using namespace seamtrack::sim;
using geometry::Vec2;
using geometry::Vec3;

namespace {
constexpr double kDeg = M_PI / 180;
constexpr double kS = 60;  // arc length of the view

testkit::Frame view(Renderer& r, const geometry::Pose& turn = geometry::Pose::Identity()) {
  // `turn` rotates the sensor about the seam point, in the seam frame.
  const geometry::Pose f = r.path().frame(kS).pose();
  return testkit::render(r, f * turn * f.inverse() * r.pose_on_seam(kS));
}

// A world point in the cross-section (y to the right, z up) of the straight seam along world x.
Vec2 section(const Vec3& w) { return {-w.y(), w.z()}; }

void expect_at(const testkit::Frame& f, Feature k, const Vec2& yz, const char* what) {
  const auto& p = f.gt.features[std::size_t(k)];
  ASSERT_TRUE(p.defined) << what << " " << to_string(k);
  EXPECT_NEAR(section(p.world).x(), yz.x(), 1e-6) << what << " " << to_string(k);
  EXPECT_NEAR(section(p.world).y(), yz.y(), 1e-6) << what << " " << to_string(k);
}

void expect_measures(const testkit::Frame& f, double gap, double width, double mismatch, double area, const char* what,
                     double area_tol = 1e-6) {
  auto near = [&](double got, double want, double tol, const char* name) {
    if (std::isnan(want))
      EXPECT_TRUE(std::isnan(got)) << what << " " << name << " = " << got << ", expected NaN";
    else
      EXPECT_NEAR(got, want, tol) << what << " " << name;
  };
  near(f.gt.gap_mm, gap, 1e-6, "gap_mm");
  near(f.gt.width_mm, width, 1e-6, "width_mm");
  near(f.gt.mismatch_mm, mismatch, 1e-6, "mismatch_mm");
  near(f.gt.area_mm2, area, area_tol, "area_mm2");
}

double shoelace(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 &u = p[i], &v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return std::abs(a) / 2;
}

Renderer make(const std::string& joint) { return testkit::renderer("seed: 3\njoint: " + joint + "\n"); }
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// V-groove with a root opening and a root face: the root is the centre of the opening at
// the depth where the bevels end, not the walls' virtual apex.
TEST(JointTruth, VGrooveRootOpening) {
  Renderer r = make("{type: v_groove, included_angle_deg: 60, depth: 10, root_gap: 2, root_face: 1.5, mismatch: 1}");
  const auto f = view(r);
  ASSERT_EQ(f.status, RenderStatus::ok);
  const double x = 1 + 8.5 * std::tan(30 * kDeg);  // half the top width: half gap + wall height x tan
  expect_at(f, Feature::left_edge, {-x, 0}, "v");
  expect_at(f, Feature::right_edge, {x, -1}, "v");
  expect_at(f, Feature::root, {0, -9}, "v");  // bevel ends at -8.5 (left) and -9.5 (right)
  EXPECT_EQ(f.gt.seam_feature, Feature::root);
  expect_measures(f, 2, 2 * x, 1, shoelace({{-x, 0}, {-1, -8.5}, {1, -9.5}, {x, -1}}), "v");
  EXPECT_FALSE(f.gt.seam_point.on_stripe);  // the opening's centre is air
}

TEST(JointTruth, ShallowWideVGroove) {
  Renderer r = make("{type: v_groove, included_angle_deg: 80, depth: 6}");
  const auto f = view(r);
  const double x = 6 * std::tan(40 * kDeg);
  expect_at(f, Feature::root, {0, -6}, "shallow");
  expect_measures(f, 0, 2 * x, 0, x * 6, "shallow");
  EXPECT_TRUE(f.gt.seam_point.on_stripe);
}

TEST(JointTruth, BevelSquareRightAndLeft) {
  {
    Renderer r = make(
        "{type: bevel, bevel_angle_deg: 45, square_side: right, depth: 8, root_gap: 1.5, root_face: 1.5, "
        "mismatch: 0.5}");
    const auto f = view(r);
    expect_at(f, Feature::left_edge, {-7.25, 0}, "bevel right");  // 0.75 + 6.5 tan 45
    expect_at(f, Feature::right_edge, {0.75, -0.5}, "bevel right");
    expect_at(f, Feature::root, {0, -6.5}, "bevel right");  // between the bevel end and the square face
    expect_measures(f, 1.5, 8, 0.5, shoelace({{-7.25, 0}, {-0.75, -6.5}, {0.75, -6.5}, {0.75, -0.5}}), "bevel right");
  }
  {
    Renderer r = make("{type: bevel, bevel_angle_deg: 40, square_side: left, depth: 8, root_face: 1, mismatch: 0.4}");
    const auto f = view(r);
    const double x = 7 * std::tan(40 * kDeg);
    expect_at(f, Feature::left_edge, {0, 0}, "bevel left");
    expect_at(f, Feature::right_edge, {x, -0.4}, "bevel left");
    expect_at(f, Feature::root, {0, -7.4}, "bevel left");  // the bevel end, on the lower plate
    expect_measures(f, 0, x, 0.4, shoelace({{0, 0}, {0, -7.4}, {x, -0.4}}), "bevel left");
  }
}

// U-groove: the root is the bottom of the rounded root (the top of the root face); the
// area is the exact arc's, within the 32-chord polygon's shortfall.
TEST(JointTruth, UGroove) {
  Renderer r = make("{type: u_groove, depth: 12, root_radius: 4, wall_angle_deg: 10, root_face: 1.5, root_gap: 1}");
  const auto f = view(r);
  ASSERT_EQ(f.status, RenderStatus::ok);
  const double b = 10 * kDeg, zr = -10.5;
  const Vec2 t(-0.5 - 4 * std::cos(b), zr + 4 - 4 * std::sin(b));  // wall meets the arc
  const double x = -t.x() - t.y() * std::tan(b);                   // half the top width
  expect_at(f, Feature::root, {0, zr}, "u");
  expect_at(f, Feature::left_edge, {-x, 0}, "u");
  expect_at(f, Feature::right_edge, {x, 0}, "u");
  // Two straight-walled halves plus the arc segments beyond their chords, plus the opening.
  const double half = shoelace({{0, 0}, {-x, 0}, t, {-0.5, zr}, {0, zr}});
  const double arc = 8 * ((M_PI / 2 - b) - std::sin(M_PI / 2 - b));
  expect_measures(f, 1, 2 * x, 0, 2 * (half + arc), "u", 0.05);
}

TEST(JointTruth, ButtClosedOpenAndBacking) {
  {
    Renderer r = make("{type: butt, gap: 0, thickness: 6, seam_line: {width: 0.4, albedo: 0.1}}");
    const auto f = view(r);
    expect_at(f, Feature::root, {0, 0}, "closed");
    expect_measures(f, 0, kNaN, 0, kNaN, "closed");
    // The dark line: the stripe at the root is dim, 20 px beside it bright; no height change.
    const int u = int(std::lround(f.gt.seam_point.pixel.x()));
    EXPECT_LT(f.gt.centre_intensity[std::size_t(u)], 0.2 * f.gt.centre_intensity[std::size_t(u + 20)]);
    const double dv = f.gt.centre_v[std::size_t(u + 20)] - f.gt.centre_v[std::size_t(u - 20)];
    EXPECT_NEAR(f.gt.centre_v[std::size_t(u)], f.gt.centre_v[std::size_t(u - 20)] + dv / 2, 0.01);
  }
  {
    Renderer r = make("{type: butt, gap: 2, thickness: 4, mismatch: -0.5}");
    const auto f = view(r);
    expect_at(f, Feature::root, {0, 0.25}, "open");
    expect_measures(f, 2, kNaN, -0.5, kNaN, "open");
  }
  {
    // Lit bottom: the stripe goes on inside the gap, on the backing at the plate thickness.
    Renderer r = make("{type: butt, gap: 2, thickness: 4, backing: true}");
    const auto f = view(r);
    expect_measures(f, 2, kNaN, 0, kNaN, "backing");
    const int u = int(std::lround(f.gt.seam_point.pixel.x()));
    const float v = f.gt.centre_v[std::size_t(u)];
    ASSERT_FALSE(std::isnan(v));
    const auto hit = r.sensor().pixel_to_world({u, v}, f.gt.w_T_e);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit.point.z(), -4, 1e-3);
  }
}

TEST(JointTruth, LapEitherSideAndEdges) {
  struct Case {
    const char* joint;
    Feature edge;
    Vec2 top;
  };
  const double s15 = 3 * std::tan(15 * kDeg);
  const Case cases[] = {
      {"{type: lap, thickness: 3}", Feature::left_edge, {0, 3}},
      {"{type: lap, thickness: 3, upper_side: right}", Feature::right_edge, {0, 3}},
      {"{type: lap, thickness: 3, upper_side: right, edge: {type: sheared, angle_deg: 15}}",
       Feature::right_edge,
       {s15, 3}},
      {"{type: lap, thickness: 3, edge: {type: sheared, angle_deg: 15}}", Feature::left_edge, {-s15, 3}},
      {"{type: lap, thickness: 3, edge: {type: rounded, radius: 1}}",
       Feature::left_edge,
       {-1 + M_SQRT1_2, 2 + M_SQRT1_2}},
  };
  for (const auto& c : cases) {
    Renderer r = make(c.joint);
    const auto f = view(r);
    expect_at(f, Feature::root, {0, 0}, c.joint);
    expect_at(f, c.edge, c.top, c.joint);
    // The step height, positive whichever side the upper plate is on.
    expect_measures(f, kNaN, kNaN, 3, kNaN, c.joint);
  }
}

// Fillet with a gap and turned off the bisector: the root stays where the web face's
// line meets the flange; the stripe lies on the turned surfaces.
TEST(JointTruth, FilletGapWebSideAndRotation) {
  for (const char* web : {"left", "right"}) {
    Renderer r = make(std::string("{type: fillet, included_angle_deg: 120, root_gap: 1, rotation_deg: 15, web_side: ") +
                      web + "}");
    const auto f = view(r);
    ASSERT_EQ(f.status, RenderStatus::ok);
    expect_at(f, Feature::root, {0, 0}, web);
    expect_measures(f, 1, kNaN, kNaN, kNaN, web);
    // Both faces' lines pass through the root at 60 deg either side of the joint's axis,
    // which is turned 15 deg anticlockwise: directions 90 + 15 -/+ 60 deg.
    int n_flange = 0, n_web = 0;
    for (int u = 0; u < f.w; u += 7) {
      const float v = f.gt.centre_v[std::size_t(u)];
      if (std::isnan(v)) continue;
      const auto hit = r.sensor().pixel_to_world({u, v}, f.gt.w_T_e);
      ASSERT_TRUE(hit);
      const Vec2 q = section(hit.point);
      if (q.norm() < 3) continue;
      const double a = std::atan2(q.y(), q.x()) / kDeg;
      const bool right_leg = std::abs(a - 45) < 1, left_leg = std::abs(a - 165) < 1;
      ASSERT_TRUE(right_leg || left_leg) << web << " u " << u << " angle " << a;
      // On the web, the face's line is offset from the root by nothing (it passes through it).
      const Vec2 d =
          right_leg ? Vec2(std::cos(45 * kDeg), std::sin(45 * kDeg)) : Vec2(std::cos(165 * kDeg), std::sin(165 * kDeg));
      EXPECT_NEAR(q.x() * d.y() - q.y() * d.x(), 0, 1e-3) << web << " u " << u;
      ((right_leg == (std::string(web) == "left")) ? n_flange : n_web)++;
    }
    EXPECT_GT(n_flange, 10) << web;
    EXPECT_GT(n_web, 10) << web;
  }
}

TEST(JointTruth, OutsideCornerApex) {
  Renderer r = make("{type: outside_corner, included_angle_deg: 100, rotation_deg: -10}");
  const auto f = view(r);
  expect_at(f, Feature::root, {0, 0}, "corner");
  EXPECT_TRUE(f.gt.seam_point.on_stripe);
  expect_measures(f, kNaN, kNaN, kNaN, kNaN, "corner");
  // The apex is the stripe's highest point in the cross-section.
  for (int u = 0; u < f.w; u += 9) {
    const float v = f.gt.centre_v[std::size_t(u)];
    if (std::isnan(v)) continue;
    const auto hit = r.sensor().pixel_to_world({u, v}, f.gt.w_T_e);
    ASSERT_TRUE(hit);
    EXPECT_LT(section(hit.point).y(), 1e-6);
  }
}

// Measurements are taken in the laser plane: tilted about the seam's lateral axis, heights
// (mismatch, area) grow by 1 / cos; turned about the vertical, widths (gap, width, area) do.
TEST(JointTruth, MeasuresAreInTheLaserPlane) {
  Renderer r = make("{type: v_groove, included_angle_deg: 60, depth: 10, root_gap: 2, root_face: 1.5, mismatch: 1}");
  const double x = 1 + 8.5 * std::tan(30 * kDeg);
  const double area = shoelace({{-x, 0}, {-1, -8.5}, {1, -9.5}, {x, -1}});
  const double a = 12 * kDeg, c = std::cos(a);
  const auto tilted = view(r, geometry::pose_from_xyz_rpy({0, 0, 0}, {0, a, 0}));
  ASSERT_EQ(tilted.status, RenderStatus::ok);
  expect_measures(tilted, 2, 2 * x, 1 / c, area / c, "tilted");
  const auto turned = view(r, geometry::pose_from_xyz_rpy({0, 0, 0}, {0, 0, a}));
  ASSERT_EQ(turned.status, RenderStatus::ok);
  expect_measures(turned, 2 / c, 2 * x / c, 1, area / c, "turned");
  // Rolled about the seam the laser plane is still the cross-section: nothing changes.
  const auto rolled = view(r, geometry::pose_from_xyz_rpy({0, 0, 0}, {a, 0, 0}));
  expect_measures(rolled, 2, 2 * x, 1, area, "rolled");
}

TEST(JointTruth, FamilyNames) {
  EXPECT_EQ(family(JointType::u_groove), "v-groove");
  EXPECT_EQ(family(JointType::outside_corner), "outside-corner");
  EXPECT_EQ(family(JointType::step), "none");
  Renderer r = make("{type: bevel}");
  EXPECT_EQ(view(r).gt.joint, JointType::bevel);
}

// The joint is visible when every point its seam point is built from is on the stripe: a
// root opening's bevel ends in the nominal view, not when a wall hides them, nor in a dropout.
TEST(JointTruth, JointVisibility) {
  const std::string v = "{type: v_groove, included_angle_deg: 40, depth: 12, root_gap: 1.5, root_face: 1}";
  Renderer r = make(v);
  EXPECT_TRUE(view(r).gt.joint_visible);
  EXPECT_FALSE(view(r, geometry::pose_from_xyz_rpy({0, 0, 0}, {0.6, 0, 0})).gt.joint_visible);  // rolled 34 deg
  Renderer dark = testkit::renderer("seed: 3\njoint: " + v +
                                    "\ndisturbances: {dropout: {count: 8, length_px: 500, residual: 0}}\n");
  const auto f = view(dark);
  EXPECT_FALSE(f.gt.joint_visible);
  EXPECT_FALSE(f.gt.features[std::size_t(Feature::left_edge)].on_stripe);
  // Nor under a saturating arc; with the arc well beside the seam it is.
  Renderer glare = testkit::renderer("seed: 3\njoint: " + v +
                                     "\ndisturbances: {arc: {behind: 0, intensity: 3000, radius: 3, flicker: 0}}\n");
  const auto g = view(glare);
  EXPECT_FALSE(g.gt.joint_visible);
  EXPECT_GT(g.gt.seam_glare, 1000);
  Renderer beside =
      testkit::renderer("seed: 3\njoint: " + v +
                        "\ndisturbances: {arc: {behind: 0, lateral: 25, intensity: 3000, radius: 3, flicker: 0}}\n");
  const auto b = view(beside);
  EXPECT_TRUE(b.gt.joint_visible);
  EXPECT_LT(b.gt.seam_glare, 100);
  // A lap's root at the foot of a square edge face is hidden (seen as a jump); sheared, it is seen.
  Renderer lap = make("{type: lap, thickness: 3}");
  EXPECT_FALSE(view(lap).gt.joint_visible);
  Renderer sheared = make("{type: lap, thickness: 3, edge: {type: sheared, angle_deg: 15}}");
  EXPECT_TRUE(view(sheared).gt.joint_visible);
}

// Multi-pass: the width between the top edges, and the area left above the bead (the
// trapezoid above the fill chord, less the bead's circular segment over the chord).
TEST(JointTruth, MultiPassWidthAndArea) {
  Renderer r = make(
      "{type: multi_pass, depth: 10, included_angle_deg: 60, root_gap: 1, beads: {count: 1, fill: 3, "
      "crown: 1}}");
  const auto f = view(r);
  const double t = std::tan(30 * kDeg), top = 2 * (0.5 + 10 * t), chord = 2 * (0.5 + 3 * t), c = 1;
  const double rad = (chord * chord / 4 + c * c) / (2 * c);
  const double segment = rad * rad * std::acos((rad - c) / rad) - (rad - c) * std::sqrt(2 * rad * c - c * c);
  expect_measures(f, kNaN, top, kNaN, (top + chord) / 2 * 7 - segment, "multi-pass", 0.05);
}
