// The centre line against the truth on tuning-set random scenes (seed 1): scenes whose
// spatter, arc or steep faces put it on the wrong thing, and a few per family.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "centre_line_score.hpp"
#include "random_eval.hpp"
#include "seamtrack/sim/random_scene.hpp"
#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/vision/pipeline.hpp"

namespace seamtrack {
namespace {

// One still of tuning-set scene (joint, disturbed, index), the extractor as on independent
// stills with the stripe's skew known (as vision_random_eval runs it).
test::CentreLineScore score(sim::JointType joint, bool disturbed, std::uint64_t index) {
  sim::RandomSceneOptions ro;
  ro.joint = joint;
  ro.disturbances = disturbed;
  const sim::Scene scene = sim::random_scene(test::kTuningSeed, index, ro);
  sim::Renderer renderer(scene);
  sim::GroundTruth truth = renderer.make_ground_truth();
  cv::Mat image(renderer.height(), renderer.width(), CV_8UC1);
  const common::MutableImageView view{image.data, image.cols, image.rows, static_cast<std::ptrdiff_t>(image.step)};
  EXPECT_EQ(renderer.render_frame(0, view, truth), sim::RenderStatus::ok);
  vision::VisionSettings vc;
  vc.joint = vision::parse_joint_type(sim::family(joint)).value_or(vision::JointType::v_groove);
  vc.roi.enabled = vc.gating.enabled = false;
  if (scene.optics.skew != 1.0) {
    constexpr double kSteepOnly = 1.0, kNeverWide = 100;
    vc.stripe.centre = vision::StripeCentre::crossings;
    vc.stripe.skew = scene.optics.skew;
    vc.stripe.steger_wide_px = kNeverWide;
    vc.stripe.steger_steep_slope = kSteepOnly;
  }
  vision::Pipeline p(vc, scene.sensor);
  auto r = p.make_result();
  p.process(image, r);
  return test::score_centre_line(r.centre, truth);
}

double missing(const test::CentreLineScore& s) { return s.lit ? double(s.missing) / double(s.lit) : 0; }

// Spatter streaks and the arc's rim below a steep V: the seam area stays on the stripe.
TEST(CentreLineFidelity, SpatterAndArcDoNotMoveTheSeamArea) {
  const auto spatter = score(sim::JointType::fillet, true, 263);
  EXPECT_GE(spatter.coverage(), 0.75);
  EXPECT_LE(spatter.false_rate(), 0.2);
  const auto arc = score(sim::JointType::fillet, true, 293);
  EXPECT_GE(arc.coverage(), 0.7);
  EXPECT_LE(arc.false_rate(), 0.05);
  const auto low = score(sim::JointType::outside_corner, true, 362);
  EXPECT_GE(low.coverage(), 0.55);
}

// An outside corner's steep face reaching 300 rows below the apex is not cut off.
TEST(CentreLineFidelity, SteepFaceKeepsItsRows) {
  const auto s = score(sim::JointType::outside_corner, false, 207);
  EXPECT_LE(missing(s), 0.02);
  EXPECT_LE(s.false_rate(), 0.12);
}

// Spatter brighter than a thin stripe, across it: the streaks give way to the stripe.
TEST(CentreLineFidelity, SpatterOnTopOfTheStripeGivesWay) {
  const auto s = score(sim::JointType::v_groove, true, 37);
  EXPECT_LE(s.false_rate(), 0.35);
  EXPECT_GE(s.coverage(), 0.55);
}

// A few disturbed scenes of every family: bounds on the whole.
TEST(CentreLineFidelity, EveryFamilyDisturbed) {
  constexpr int kPerFamily = 6;
  test::CentreLineScore all;
  std::uint64_t index = 0;
  for (const auto j : {sim::JointType::v_groove, sim::JointType::u_groove, sim::JointType::butt, sim::JointType::fillet,
                       sim::JointType::lap, sim::JointType::outside_corner, sim::JointType::multi_pass})
    for (int k = 0; k < kPerFamily; ++k) all.add(score(j, true, index++));
  std::printf("centre line, %d disturbed scenes: %.1f %% within 1 px, %.1f %% without a centre, %.2f %% false\n",
              all.frames, 100 * all.coverage(), 100 * missing(all), 100 * all.false_rate());
  EXPECT_GE(all.coverage(), 0.83);
  EXPECT_LE(all.false_rate(), 0.055);
  EXPECT_LE(all.median_px(), 0.25);
}

}  // namespace
}  // namespace seamtrack
