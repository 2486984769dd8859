// Random scenes: deterministic per (set seed, index), inside their documented ranges,
// every family drawn, clean scenes clean, and every drawn scene renders its seam.
#include <gtest/gtest.h>

#include <map>

#include "seamtrack/sim/ground_truth_json.hpp"
#include "seamtrack/sim/random_scene.hpp"
#include "sim_test_util.hpp"

using namespace seamtrack;
using namespace seamtrack::sim;

namespace {
constexpr double kRad = M_PI / 180;
constexpr std::uint64_t kTuningSet = 1;
}  // namespace

TEST(RandomScene, SameSeedAndIndexGiveTheSameScene) {
  for (std::uint64_t i : {0u, 1u, 17u, 123456u}) {
    const auto a = draw_random_scene(kTuningSet, i), b = draw_random_scene(kTuningSet, i);
    EXPECT_EQ(to_json(a.scene).dump(), to_json(b.scene).dump()) << i;
    EXPECT_EQ(to_json(a.draw).dump(), to_json(b.draw).dump()) << i;
    EXPECT_NE(to_json(a.scene).dump(), to_json(draw_random_scene(kTuningSet, i + 1).scene).dump()) << i;
    EXPECT_NE(to_json(a.scene).dump(), to_json(draw_random_scene(kTuningSet + 1, i).scene).dump()) << i;
  }
  // And the frames are the same bit for bit.
  Renderer ra(random_scene(kTuningSet, 5)), rb(random_scene(kTuningSet, 5));
  EXPECT_EQ(testkit::render(ra, ra.pose_at(0)).pixels, testkit::render(rb, rb.pose_at(0)).pixels);
}

TEST(RandomScene, DrawsStayInTheirRanges) {
  std::map<JointType, int> seen;
  int negatives = 0, disturbed = 0, arcs = 0, beside = 0;
  constexpr int kN = 4000;
  for (int i = 0; i < kN; ++i) {
    const auto [s, d] = draw_random_scene(kTuningSet, std::uint64_t(i));
    ++seen[s.joint.type];
    EXPECT_EQ(d.joint, s.joint.type);
    EXPECT_EQ(d.family, family(s.joint.type));
    negatives += s.joint.type == JointType::flat || s.joint.type == JointType::step;
    EXPECT_EQ(s.frames, 1);
    EXPECT_EQ(s.sensor.width, 768);
    EXPECT_EQ(s.sensor.height, 576);
    ASSERT_GE(d.fwhm_px, 3);
    ASSERT_LE(d.fwhm_px, 12);
    EXPECT_EQ(s.optics.fwhm_px, d.fwhm_px);
    ASSERT_LE(std::abs(d.tilt_deg), 15);
    ASSERT_LE(std::abs(d.roll_deg), 15);
    EXPECT_NEAR(s.motion.offset_rpy.y(), d.tilt_deg * kRad, 1e-12);
    EXPECT_NEAR(s.motion.offset_rpy.x(), d.roll_deg * kRad, 1e-12);
    const auto& j = s.joint;
    ASSERT_GE(j.root_gap, 0);
    ASSERT_LE(j.root_gap, 3);
    ASSERT_LE(j.root_face, 3);
    ASSERT_LT(j.root_face, j.depth);
    ASSERT_LE(std::abs(j.mismatch), 2);
    switch (j.type) {
      case JointType::v_groove:
        ASSERT_GE(j.included_angle, 40 * kRad - 1e-12);
        ASSERT_LE(j.included_angle, 100 * kRad + 1e-12);
        break;
      case JointType::fillet:
        ASSERT_GE(j.included_angle, 60 * kRad - 1e-12);
        ASSERT_LE(j.included_angle, 135 * kRad + 1e-12);
        ASSERT_LE(j.root_gap, 2);
        break;
      case JointType::butt: ASSERT_LE(j.gap, 3); break;
      case JointType::u_groove: ASSERT_GE(j.depth - j.root_face, j.root_radius * (1 - std::sin(j.wall_angle))); break;
      case JointType::multi_pass: ASSERT_LT(j.bead_fill, j.depth - j.root_face); break;
      default: break;
    }
    disturbed += d.disturbed();
    arcs += d.arc;
    beside += d.arc_beside;
    EXPECT_EQ(d.arc, s.disturbances.arc.enabled);
    EXPECT_EQ(d.arc_intensity, d.arc ? s.disturbances.arc.intensity : 0.0);
    EXPECT_EQ(d.dropout, s.disturbances.dropout.enabled);
  }
  // Negatives 5 % each, the eight joint types share the rest evenly.
  for (JointType t : kJointTypes) {
    const bool negative = t == JointType::flat || t == JointType::step;
    EXPECT_NEAR(double(seen[t]) / kN, negative ? 0.05 : 0.9 / 8, 0.02) << to_string(t);
  }
  EXPECT_NEAR(double(negatives) / kN, 0.1, 0.02);
  EXPECT_NEAR(double(arcs) / kN, 0.5, 0.03);
  EXPECT_NEAR(double(beside) / arcs, 0.4, 0.04);
  EXPECT_GT(disturbed, kN / 2);
}

TEST(RandomScene, OptionsChooseTheJointAndCleanScenes) {
  RandomSceneOptions o;
  o.joint = JointType::lap;
  o.disturbances = false;
  for (std::uint64_t i = 0; i < 300; ++i) {
    const auto [s, d] = draw_random_scene(kTuningSet, i, o);
    EXPECT_EQ(s.joint.type, JointType::lap);
    EXPECT_FALSE(d.disturbed());
    EXPECT_EQ(d.arc_intensity, 0);
    const auto& w = s.disturbances;
    EXPECT_FALSE(w.arc.enabled || w.spatter.enabled || w.smoke.enabled || w.reflection.enabled || w.dirt.enabled ||
                 w.scrap.enabled || w.dropout.enabled);
  }
}

// Every drawn scene sees its seam: the laser plane crosses it, the seam point is in the
// image, the measurement truth is there for the families that define it.
TEST(RandomScene, EveryDrawnSceneRendersItsSeam) {
  int on_stripe = 0;
  constexpr int kN = 80;
  for (int i = 0; i < kN; ++i) {
    Renderer r(random_scene(kTuningSet, std::uint64_t(i)));
    const auto f = testkit::render(r, r.pose_at(0));
    ASSERT_EQ(f.status, RenderStatus::ok) << i;
    ASSERT_TRUE(f.gt.seam_point.defined) << i;
    EXPECT_TRUE(f.gt.seam_point.in_image) << i;
    on_stripe += f.gt.seam_point.on_stripe;
    const auto t = r.scene().joint.type;
    const bool gap = t == JointType::v_groove || t == JointType::u_groove || t == JointType::bevel ||
                     t == JointType::butt || t == JointType::fillet;
    EXPECT_EQ(std::isfinite(f.gt.gap_mm), gap) << i << " " << to_string(t);
    const bool mismatch = (gap && t != JointType::fillet) || t == JointType::lap;
    EXPECT_EQ(std::isfinite(f.gt.mismatch_mm), mismatch) << i << " " << to_string(t);
  }
  EXPECT_GT(on_stripe, kN / 3);
}

// Dropouts dim the stripe over stretches and take the features there off the stripe;
// an arc beside the seam glows off the seam.
TEST(RandomScene, DropoutsAndArcBesideTheSeam) {
  Renderer r = testkit::renderer(
      "seed: 3\njoint: {type: flat}\ndisturbances: {dropout: {count: 3, length_px: 60, residual: 0.02}}\n");
  const auto f = testkit::render(r, r.pose_on_seam(60), 4);
  ASSERT_EQ(f.gt.n_dropouts, 3u);
  for (std::size_t k = 0; k < f.gt.n_dropouts; ++k) {
    const int u = int((f.gt.dropouts[k][0] + f.gt.dropouts[k][1]) / 2);
    if (u < 0 || u >= f.w) continue;
    int peak = 0;
    for (int v = 0; v < f.h; ++v) peak = std::max(peak, f.at(u, v));
    EXPECT_LT(peak, 12) << u;
    EXPECT_LT(f.gt.centre_intensity[std::size_t(u)], 10) << u;
  }
  Renderer over = testkit::renderer("seed: 3\njoint: {type: flat}\ndisturbances: {arc: {behind: 10, flicker: 0}}\n");
  Renderer beside =
      testkit::renderer("seed: 3\njoint: {type: flat}\ndisturbances: {arc: {behind: 10, lateral: 12, flicker: 0}}\n");
  const auto a = testkit::render(over, over.pose_on_seam(60)), b = testkit::render(beside, beside.pose_on_seam(60));
  auto brightest_u = [](const testkit::Frame& x) {
    double su = 0, n = 0;
    for (int v = 0; v < x.h; ++v)
      for (int u = 0; u < x.w; ++u)
        if (x.at(u, v) == 255) su += u, ++n;
    return su / n;
  };
  EXPECT_GT(std::abs(brightest_u(a) - brightest_u(b)), 80);  // 12 mm at ~11 px/mm
}
