#include <gtest/gtest.h>

#include <algorithm>

#include "seamtrack/geometry/pose.hpp"
#include "sim_test_util.hpp"

using namespace seamtrack;
using namespace seamtrack::sim;
using geometry::Vec2;
using geometry::Vec3;

namespace {
const char* kJoints[] = {
    "{type: v_groove, included_angle_deg: 60, depth: 8}",
    "{type: v_groove, included_angle_deg: 70, depth: 10, root_gap: 2, root_face: 1.5, mismatch: 0.8}",
    "{type: butt, gap: 1.5, thickness: 6, mismatch: 0.5}",
    "{type: lap, thickness: 3}",
    "{type: fillet, included_angle_deg: 90}",
    "{type: multi_pass, depth: 10, included_angle_deg: 60, beads: {count: 2, fill: 4, crown: 1}}",
    "{type: flat}",
    "{type: step, height: 6, width: 16}",
    "{type: bevel, bevel_angle_deg: 45, depth: 8, root_gap: 1.5, root_face: 1.5, mismatch: 0.5}",
    "{type: bevel, square_side: left, depth: 8, root_face: 1}",
    "{type: u_groove, depth: 12, root_radius: 4, wall_angle_deg: 10, root_face: 1.5, root_gap: 1}",
    "{type: butt, gap: 0, thickness: 6}",
    "{type: butt, gap: 2, thickness: 4, backing: true}",
    "{type: lap, thickness: 3, upper_side: right, edge: {type: rounded, radius: 1}}",
    "{type: fillet, included_angle_deg: 120, root_gap: 1, web_side: right, rotation_deg: 15}",
    "{type: outside_corner, included_angle_deg: 100, rotation_deg: -10}",
};
std::string scene(const std::string& joint, const std::string& extra = "") {
  return "seed: 7\njoint: " + joint + "\n" + extra;
}
}  // namespace

// On a clean frame the sub-pixel brightest position of each column is within 0.1 px
// of the true centre line (away from corners, where a column sees two stripe legs).
TEST(Renderer, CleanColumnPeaksMatchTheCentreLine) {
  for (const char* joint : kJoints) {
    Renderer r = testkit::renderer(scene(joint));
    const auto f = testkit::render(r, r.pose_at(0));
    ASSERT_EQ(f.status, RenderStatus::ok) << joint;
    // Corners: feature points, and kinks of the centre line (bead junctions, scrap).
    std::vector<double> corner_u;
    for (const auto& p : f.gt.features)
      if (p.defined) corner_u.push_back(p.pixel.x());
    for (int u = 1; u + 1 < f.w; ++u) {
      const auto& c = f.gt.centre_v;
      const double d2 = c[std::size_t(u - 1)] - 2 * c[std::size_t(u)] + c[std::size_t(u + 1)];
      if (!(std::abs(d2) < 0.3)) corner_u.push_back(u);
    }
    int checked = 0;
    double worst = 0;
    for (int u = 0; u < f.w; ++u) {
      const float v = f.gt.centre_v[std::size_t(u)];
      if (std::isnan(v) || f.gt.crossings[std::size_t(u)] != 1 || v < 8 || v > f.h - 9) continue;
      if (std::any_of(corner_u.begin(), corner_u.end(), [&](double c) { return std::abs(c - u) < 8; })) continue;
      // Neighbouring columns must be single crossings too (no corner within the blur).
      if (u < 3 || u > f.w - 4 || f.gt.crossings[std::size_t(u - 3)] != 1 || f.gt.crossings[std::size_t(u + 3)] != 1)
        continue;
      // Steep legs are drawn row-wise; a column fit does not apply to them.
      if (std::abs(f.gt.centre_v[std::size_t(u + 1)] - f.gt.centre_v[std::size_t(u - 1)]) > 2) continue;
      if (f.gt.centre_intensity[std::size_t(u)] < 30) continue;
      const double err = std::abs(testkit::column_peak(f, u) - v);
      worst = std::max(worst, err);
      ++checked;
    }
    EXPECT_GT(checked, 300) << joint;
    EXPECT_LT(worst, 0.1) << joint;
  }
}

// Ground truth in mm projects onto the ground truth in pixels, and every feature
// point lies on the laser plane (so triangulating its pixel gives it back).
TEST(Renderer, ProjectedGroundTruthEqualsPixelGroundTruth) {
  // Straight, and on an arc with height change and twist.
  const char* paths[] = {"",
                         "path: {segments: [{line: 15}, {arc: {radius: 120, angle_deg: -60}}], rise_per_m: 40, "
                         "twist_deg_per_m: 8}\nmotion: {start: 25}\n"};
  for (const char* path : paths)
    for (const char* joint : kJoints) {
      Renderer r = testkit::renderer(scene(joint, path));
      const auto f = testkit::render(r, r.pose_at(0.4));
      ASSERT_EQ(f.status, RenderStatus::ok) << joint << " " << path;
      const auto& sensor = r.sensor();
      int n = 0;
      for (const auto& p : f.gt.features) {
        if (!p.defined) continue;
        ++n;
        const auto from_camera = sensor.camera_to_pixel(p.camera);
        const auto from_ee = sensor.end_effector_to_pixel(p.end_effector);
        const auto from_world = sensor.end_effector_to_pixel(f.gt.w_T_e.inverse() * p.world);
        ASSERT_TRUE(from_camera && from_ee && from_world);
        EXPECT_LT((*from_camera - p.pixel).norm(), 1e-6) << joint;
        EXPECT_LT((*from_ee - p.pixel).norm(), 1e-6) << joint;
        EXPECT_LT((*from_world - p.pixel).norm(), 1e-6) << joint;
        const auto back = sensor.pixel_to_world(p.pixel, f.gt.w_T_e);
        ASSERT_TRUE(back);
        EXPECT_LT((back.point - p.world).norm(), 1e-6) << joint;
      }
      EXPECT_GE(n, 1) << joint;
      EXPECT_TRUE(f.gt.seam_point.defined) << joint;
    }
}

// The centre line triangulates onto the workpiece: on the flat plate every column's
// centre lies at world z = 0 and across the seam where the laser plane cuts it.
TEST(Renderer, CentreLineTriangulatesOntoTheSurface) {
  Renderer r = testkit::renderer(scene("{type: flat, half_width: 80}", "path: {start: [10, 20, 5]}\n"));
  const auto pose = r.pose_on_seam(50) * geometry::pose_from_xyz_rpy({0, 0, 0}, {0.05, -0.04, 0.1});
  const auto f = testkit::render(r, pose);
  ASSERT_EQ(f.status, RenderStatus::ok);
  int n = 0;
  for (int u = 0; u < f.w; ++u) {
    const float v = f.gt.centre_v[std::size_t(u)];
    if (std::isnan(v)) continue;
    const auto hit = r.sensor().pixel_to_world({u, v}, pose);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit.point.z(), 5, 1e-4) << u;
    ++n;
  }
  EXPECT_EQ(n, f.w);  // a plate fills the whole width
}

// The features stay on the workpiece whatever the pose: with the sensor shifted and
// tilted, the V root is still the root (world y = 0, z = -depth).
TEST(Renderer, ArbitraryPoseSeesTheSameSeam) {
  Renderer r = testkit::renderer(scene(kJoints[0]));
  for (const Vec3& off : {Vec3(0, 0, 0), Vec3(0, 3, 0), Vec3(0, -2, 4)}) {
    const auto pose = r.pose_on_seam(60) * geometry::pose_from_xyz_rpy(off, {0.02, 0.03, -0.05});
    const auto f = testkit::render(r, pose);
    ASSERT_EQ(f.status, RenderStatus::ok);
    const auto& root = f.gt.features[std::size_t(Feature::root)];
    EXPECT_NEAR(root.world.y(), 0, 1e-9);
    EXPECT_NEAR(root.world.z(), -8, 1e-9);
    EXPECT_TRUE(root.on_stripe);
  }
  // A lateral offset moves the root in the image.
  const auto a = testkit::render(r, r.pose_on_seam(60));
  const auto b = testkit::render(r, r.pose_on_seam(60) * geometry::pose_from_xyz_rpy({0, 0, 2}, {0, 0, 0}));
  EXPECT_GT((a.gt.seam_point.pixel - b.gt.seam_point.pixel).norm(), 10);
}

// Through a butt joint's gap the laser finds no surface: no stripe between the edges.
TEST(Renderer, ButtGapIsDark) {
  Renderer r = testkit::renderer(scene("{type: butt, gap: 2, thickness: 6}"));
  const auto f = testkit::render(r, r.pose_at(0));
  const auto& le = f.gt.features[std::size_t(Feature::left_edge)];
  const auto& re = f.gt.features[std::size_t(Feature::right_edge)];
  ASSERT_LT(le.pixel.x() + 10, re.pixel.x());
  // Only the gap's walls, lit at grazing incidence, show there: a few grey levels at most.
  for (int u = int(le.pixel.x()) + 4; u < int(re.pixel.x()) - 4; ++u) {
    EXPECT_LT(f.gt.centre_intensity[std::size_t(u)], 10) << u;
    int peak = 0;
    for (int v = 0; v < f.h; ++v) peak = std::max(peak, f.at(u, v));
    EXPECT_LT(peak, 10) << u;
  }
  EXPECT_FALSE(f.gt.features[std::size_t(Feature::root)].on_stripe);  // the gap's middle is air
  EXPECT_TRUE(le.on_stripe);
}

// Where a plate ends, the stripe's brightness along it (summed across the stripe)
// falls to half exactly at the edge's ground truth: the lens blurs the end like any
// edge, the end is neither cut short nor drawn long.
namespace {
double stripe_half_point(const testkit::Frame& f, const Vec2& edge, int inside) {
  // `inside` is the side of the edge the stripe lies on (-1: smaller u). The stripe's
  // line comes from the ground-truth centre 6..20 px inside the edge.
  const int ua = int(std::lround(edge.x())) + inside * 20, ub = int(std::lround(edge.x())) + inside * 6;
  const double va = f.gt.centre_v[std::size_t(ua)], vb = f.gt.centre_v[std::size_t(ub)];
  const double slope = (vb - va) / (ub - ua);
  auto column = [&](int u) {
    const int vc = int(std::lround(vb + slope * (u - ub)));
    double sum = 0;
    for (int v = vc - 7; v <= vc + 7; ++v) sum += f.at(u, v);
    return sum;
  };
  std::vector<double> plateau;
  for (int u = ua; u != ub; u -= inside) plateau.push_back(column(u));
  std::nth_element(plateau.begin(), plateau.begin() + long(plateau.size() / 2), plateau.end());
  const double half = 0.5 * plateau[plateau.size() / 2];
  for (int u = ub;; u -= inside) {
    const double a = column(u), b = column(u - inside);
    if (b < half) return u - inside * (a - half) / (a - b);
  }
}
}  // namespace

TEST(Renderer, StripeEndsAtTheEdgeGroundTruth) {
  const std::string quiet = "optics: {read_noise: 0, shot_noise: 0}\n";
  for (const char* joint : {"{type: butt, gap: 2, thickness: 6}", "{type: butt, gap: 3, thickness: 6, mismatch: 1}",
                            "{type: lap, thickness: 4}"}) {
    Renderer r = testkit::renderer(scene(joint, quiet));
    for (double t : {0.0, 0.37, 0.81}) {
      const auto f = testkit::render(r, r.pose_at(t));
      ASSERT_EQ(f.status, RenderStatus::ok);
      const auto& le = f.gt.features[std::size_t(Feature::left_edge)];
      ASSERT_TRUE(le.on_stripe) << joint;
      EXPECT_NEAR(stripe_half_point(f, le.pixel, -1), le.pixel.x(), 0.15) << joint << " left, t " << t;
      const auto& re = f.gt.features[std::size_t(Feature::right_edge)];
      if (re.defined) {
        EXPECT_NEAR(stripe_half_point(f, re.pixel, +1), re.pixel.x(), 0.15) << joint << " right, t " << t;
      }
    }
  }
}

// A step block's top corners are lit and seen even where the side face is not.
TEST(Renderer, StepCornersAreOnTheStripe) {
  Renderer r = testkit::renderer(scene("{type: step, height: 6, width: 16}"));
  const auto f = testkit::render(r, r.pose_at(0));
  EXPECT_TRUE(f.gt.features[std::size_t(Feature::left_edge)].on_stripe);
  EXPECT_TRUE(f.gt.features[std::size_t(Feature::right_edge)].on_stripe);
}

// Occlusion: tilting the sensor about the seam until one groove wall hides the root
// turns the root off the stripe, and the columns there lose their centre line.
TEST(Renderer, GrooveWallsOccludeTheRoot) {
  Renderer r = testkit::renderer(scene("{type: v_groove, included_angle_deg: 40, depth: 12}"));
  const auto straight = testkit::render(r, r.pose_on_seam(60));
  EXPECT_TRUE(straight.gt.features[std::size_t(Feature::root)].on_stripe);
  // Roll the sensor 35 deg about the seam tangent: the camera looks across the groove.
  const auto tilted =
      testkit::render(r, r.path().frame(60).pose() * geometry::pose_from_xyz_rpy({0, 0, 0}, {0.6, 0, 0}) *
                             r.path().frame(60).pose().inverse() * r.pose_on_seam(60));
  ASSERT_EQ(tilted.status, RenderStatus::ok);
  EXPECT_FALSE(tilted.gt.features[std::size_t(Feature::root)].on_stripe);
}

// A seed reproduces a frame bit for bit, with every disturbance on; another seed or
// another frame index gives another frame.
TEST(Renderer, SeedReproducesFramesBitForBit) {
  const std::string noisy =
      "optics: {preset: realistic}\n"
      "disturbances: {arc: {}, spatter: {}, smoke: {}, reflection: {}, dirt: {patches_per_m: 40}, scrap: {at: 20}}\n";
  Renderer a = testkit::renderer(scene(kJoints[5], noisy)), b = testkit::renderer(scene(kJoints[5], noisy));
  const auto fa = testkit::render(a, a.pose_at(0.2), 5), fb = testkit::render(b, b.pose_at(0.2), 5);
  EXPECT_EQ(fa.pixels, fb.pixels);
  EXPECT_TRUE(fa.gt.arc_on);
  const auto fc = testkit::render(a, a.pose_at(0.2), 6);
  EXPECT_NE(fa.pixels, fc.pixels);
  Renderer c = testkit::renderer("seed: 8\njoint: " + std::string(kJoints[5]) + "\n" + noisy);
  EXPECT_NE(fa.pixels, testkit::render(c, c.pose_at(0.2), 5).pixels);
  // And re-rendering with the same renderer gives the same frame again (no hidden state).
  EXPECT_EQ(fa.pixels, testkit::render(a, a.pose_at(0.2), 5).pixels);
}

// Multi-pass: the geometric centre (32) of a symmetric groove lies on the seam's
// centre plane, and its foot on the main vector between the edges.
TEST(Renderer, MultiPassCentreIsTheGroovesMiddle) {
  Renderer r = testkit::renderer(scene(kJoints[5]));
  const auto f = testkit::render(r, r.pose_on_seam(60));
  const auto& foot = f.gt.features[std::size_t(Feature::centre_foot)];
  const auto& centre = f.gt.features[std::size_t(Feature::centre)];
  ASSERT_TRUE(foot.defined && centre.defined);
  EXPECT_EQ(f.gt.seam_feature, Feature::centre_foot);
  const auto& le = f.gt.features[std::size_t(Feature::left_edge)];
  const auto& re = f.gt.features[std::size_t(Feature::right_edge)];
  // The foot is on the chord between the edges, near its middle.
  const Vec3 chord = re.world - le.world;
  const double t = (foot.world - le.world).dot(chord) / chord.squaredNorm();
  EXPECT_NEAR(t, 0.5, 0.03);
  EXPECT_LT((le.world + t * chord - foot.world).norm(), 0.01);
  EXPECT_NEAR(foot.world.y(), 0, 0.3);
  EXPECT_GT(centre.pixel.y(), foot.pixel.y());  // the groove lies below the main vector in this view

  // (32) recomputed here from the frame's own centre line (clean scene: the visible
  // line is the clean profile) between the edge columns, against the main vector.
  const Vec2 a = le.pixel, b = re.pixel;
  double area = 0, mu = 0, mv = 0;
  int cols = 0;
  for (int u = int(std::ceil(a.x())); u <= int(std::floor(b.x())); ++u) {
    const double yp = f.gt.centre_v[std::size_t(u)];
    if (std::isnan(yp)) continue;
    const double yv = a.y() + (b.y() - a.y()) * (u - a.x()) / (b.x() - a.x());
    area += yp - yv, mu += u * (yp - yv), mv += 0.5 * (yp * yp - yv * yv), ++cols;
  }
  ASSERT_GT(cols, 50);
  EXPECT_NEAR(centre.pixel.x(), mu / area, 0.01);
  EXPECT_NEAR(centre.pixel.y(), mv / area, 0.01);
  // The foot is the perpendicular foot of the centre on the main vector.
  const Vec2 d = (b - a).normalized();
  EXPECT_NEAR((centre.pixel - foot.pixel).dot(d), 0, 1e-6);
  EXPECT_NEAR((foot.pixel - a).x() * d.y() - (foot.pixel - a).y() * d.x(), 0, 1e-6);
}

TEST(Renderer, RejectsBadPosesAndImages) {
  Renderer r = testkit::renderer(scene(kJoints[0]));
  auto gt = r.make_ground_truth();
  std::vector<std::uint8_t> px(std::size_t(r.width()) * std::size_t(r.height()));
  geometry::Pose bad = r.pose_at(0);
  bad.matrix()(0, 0) = std::nan("");
  EXPECT_EQ(r.render(bad, 0, {px.data(), r.width(), r.height(), r.width()}, gt), RenderStatus::bad_pose);
  EXPECT_EQ(r.render(r.pose_at(0), 0, {px.data(), r.width() - 1, r.height(), r.width()}, gt), RenderStatus::bad_image);
  // Far away from the workpiece the laser plane meets no seam within reach.
  geometry::Pose away = r.pose_at(0);
  away.linear() = geometry::pose_from_xyz_rpy({0, 0, 0}, {0, 0, M_PI / 2}).linear() * away.linear();
  const auto status = r.render(away, 0, {px.data(), r.width(), r.height(), r.width()}, gt);
  EXPECT_EQ(status, RenderStatus::no_seam_crossing);
}

namespace {
// A split-Gaussian cut through a stripe: from the crossings of 30 % and 80 % of the peak on
// each side of the maximum, the widths below and above the mode and the mode itself.
struct SplitFit {
  double mode = 0, s_lo = 0, s_hi = 0;
};
// g's maximum is looked for within 3 px of its middle (another leg may be in the cut).
SplitFit split_fit(const std::vector<double>& g) {
  const std::size_t mid = g.size() / 2;
  const auto imax = std::size_t(std::max_element(g.begin() + long(mid) - 3, g.begin() + long(mid) + 4) - g.begin());
  const double peak = g[imax];
  auto crossing = [&](double level, int step) {
    const double l = level * peak;
    for (std::size_t i = imax;; i += std::size_t(step)) {
      const std::size_t j = i + std::size_t(step);
      if (j >= g.size()) return double(i);
      if (g[j] < l) return double(i) + step * (g[i] - l) / (g[i] - g[j]);
    }
  };
  const double k30 = std::sqrt(2 * std::log(1 / 0.3)), k80 = std::sqrt(2 * std::log(1 / 0.8));
  SplitFit f;
  f.s_lo = (crossing(0.8, -1) - crossing(0.3, -1)) / (k30 - k80);
  f.s_hi = (crossing(0.3, 1) - crossing(0.8, 1)) / (k30 - k80);
  f.mode = crossing(0.8, -1) + f.s_lo * k80;
  return f;
}
}  // namespace

// The skew is across the stripe whatever its direction in the image: on a narrow V-groove's
// steep walls (drawn row by row) the row cut is a split Gaussian with the scene's skew, its
// wide side on the side of the wall that a flat face's wide side (+v or -v) points to, and
// its mode on the wall's exact image line (the feature pixels it joins: a straight wall is a
// straight image line); skew 1 stays symmetric.
TEST(Renderer, SteepStripeIsSkewedAcrossItself) {
  for (const double skew : {1.0, 2.0}) {
    SCOPED_TRACE(skew);
    Renderer r = testkit::renderer(scene("{type: v_groove, included_angle_deg: 40, depth: 12}",
                                         "optics: {fwhm_px: 8, skew: " + std::to_string(skew) + "}\n"));
    const auto f = testkit::render(r, r.pose_at(0));
    ASSERT_EQ(f.status, RenderStatus::ok);
    auto at = [&](int u, int v) { return double(f.at(u, v)); };
    // A flat face (the left plate's top, 20 px in from its edge): the column cut's wide side.
    const Vec2 le = f.gt.features[std::size_t(Feature::left_edge)].pixel,
               re = f.gt.features[std::size_t(Feature::right_edge)].pixel,
               root = f.gt.features[std::size_t(Feature::root)].pixel;
    const int uf = int(std::min(le.x(), re.x())) - 20, vf = int(std::lround(f.gt.centre_v[std::size_t(uf)]));
    std::vector<double> col;
    for (int v = vf - 20; v <= vf + 20; ++v) col.push_back(at(uf, v));
    const SplitFit cf = split_fit(col);
    EXPECT_NEAR(cf.s_hi / cf.s_lo, skew, 0.1);
    const double far_v = skew > 1 ? (cf.s_hi > cf.s_lo ? 1 : -1) : 1;  // image v direction of the far side
    int steep_rows = 0;
    double mode_bias = 0;
    for (const auto& [a, b] : {std::pair{le, root}, std::pair{root, re}}) {
      const double du_dv = (b.x() - a.x()) / (b.y() - a.y());
      if (std::abs(du_dv) >= 1) continue;  // drawn column by column
      ASSERT_GT(std::abs(du_dv), 0.1) << "a steep wall, not a vertical one: its far side is clear";
      // The side of the wall's image line that +far_v lies on, as +1 (+u) or -1 (-u).
      const double far_u = (-du_dv * far_v > 0) ? 1 : -1;
      const double v0 = std::min(a.y(), b.y()), v1 = std::max(a.y(), b.y());
      for (int v = int(std::ceil(v0 + 0.2 * (v1 - v0))); v <= int(v1 - 0.2 * (v1 - v0)); ++v) {
        const double u_true = a.x() + (v - a.y()) * du_dv;
        const int uc = int(std::lround(u_true));
        std::vector<double> row;
        for (int u = uc - 20; u <= uc + 20; ++u) row.push_back(at(u, v));
        const SplitFit rf = split_fit(row);
        const double s_far = far_u > 0 ? rf.s_hi : rf.s_lo, s_near = far_u > 0 ? rf.s_lo : rf.s_hi;
        EXPECT_NEAR(s_far / s_near, skew, 0.12) << "row " << v;
        EXPECT_NEAR(uc - 20 + rf.mode, u_true, 0.3) << "row " << v;  // 8-bit grey levels
        mode_bias += uc - 20 + rf.mode - u_true;
        ++steep_rows;
      }
    }
    ASSERT_GT(steep_rows, 40);
    EXPECT_NEAR(mode_bias / steep_rows, 0, 0.05);
  }
}
