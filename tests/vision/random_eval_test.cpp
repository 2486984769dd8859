// The extractor on the first scenes of the evaluation set (random joints, parameters,
// optics and welding light), scored by vision_random_eval's rules. The targets
// where the extractor meets them; elsewhere the bounds docs/results/vision-accuracy.md
// reports, so a regression fails.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "random_eval.hpp"
#include "seamtrack/sim/random_scene.hpp"
#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/vision/pipeline.hpp"

using namespace seamtrack;

namespace {

constexpr int kScenesPerJoint = 12;

const test::EvalReport& report() {
  static const test::EvalReport r = [] {
    test::EvalOptions o;
    o.per_family = kScenesPerJoint;
    return test::evaluate(o);
  }();
  return r;
}

const test::Score& scores(const char* joint, const char* condition) {
  static const test::Score none;
  const auto it = report().by_joint.find({joint, condition});
  return it == report().by_joint.end() ? none : it->second;
}

}  // namespace

// Flat plates, raised blocks, and the same with the laser off: never ok, whichever family is tried.
TEST(RandomScenes, NoJointIsNeverOk) {
  ASSERT_FALSE(report().negatives.empty());
  for (const auto& [key, s] : report().negatives) {
    EXPECT_GT(s.frames, 0) << key.first << ", " << key.second;
    EXPECT_EQ(s.false_ok, 0) << key.second << " reported on a frame with " << key.first;
  }
  const auto none = report().classification.find("none");
  ASSERT_NE(none, report().classification.end());
  EXPECT_EQ(none->second.wrong, 0) << "joint: auto named a family on a frame without a joint";
}

// Every simulated family has an extractor that reads some of its frames.
TEST(RandomScenes, EveryJointIsRead) {
  test::print_markdown(report(), stdout);
  EXPECT_TRUE(report().unsupported.empty()) << "a simulated family the extractor does not read";
  for (const auto& [key, s] : report().by_joint) {
    const std::string what = key.first + ", " + key.second;
    ASSERT_GT(s.visible, 0) << what;
    if (key.second == "clean") {
      EXPECT_GT(s.detected, 0) << what;
    }
  }
}

// The corner joints and multi-pass on clean scenes: every ok within 1 px.
TEST(RandomScenes, CornerJointsAndMultiPassCleanWithinOnePixel) {
  for (const char* joint : {"fillet", "outside_corner", "multi_pass"}) {
    const auto& s = scores(joint, "clean");
    ASSERT_GT(s.detected, 0) << joint;
    EXPECT_GE(s.ok_within_1px(), 0.995) << joint;
    EXPECT_LE(s.rms_px(), 0.5) << joint;
  }
}

// Wrong points reported ok, over every family and condition (regression bound).
TEST(RandomScenes, FewFalseOk) {
  int false_ok = 0, detected = 0;
  for (const auto& [key, s] : report().by_joint) false_ok += s.false_ok, detected += s.detected;
  EXPECT_GT(detected, 0);
  EXPECT_LE(false_ok, 3);
}

// Disturbed scenes of the tuning set (seed 1) that were once reported ok far from the
// seam: right within 1 px or refused. A dirt patch on one plate of a butt read as its
// gap, 167 and 240 px from the joint; an outside corner read where a spatter streak
// the stripe's chain had linked into left it, 139 px off.
TEST(RandomScenes, TuningFramesOnceFarOffAreRightOrRefused) {
  struct Case {
    sim::JointType joint;
    std::uint64_t index;
  };
  for (const Case c : {Case{sim::JointType::butt, 7000065}, Case{sim::JointType::butt, 7000369},
                       Case{sim::JointType::outside_corner, 13000022}}) {
    sim::RandomSceneOptions ro;
    ro.joint = c.joint;
    const sim::RandomScene rs = sim::draw_random_scene(1, c.index, ro);
    sim::Renderer renderer(rs.scene);
    sim::GroundTruth truth = renderer.make_ground_truth();
    cv::Mat image(renderer.height(), renderer.width(), CV_8UC1);
    const common::MutableImageView view{image.data, image.cols, image.rows, std::ptrdiff_t(image.step)};
    ASSERT_EQ(renderer.render_frame(0, view, truth), sim::RenderStatus::ok) << c.index;
    const auto family = vision::parse_joint_type(sim::family(c.joint));
    ASSERT_TRUE(family);
    vision::Pipeline p(test::still_settings(*family, rs.scene), rs.scene.sensor);
    auto r = p.make_result();
    p.process(image, r);
    if (r.ok()) {
      EXPECT_LE((r.seam.uv - truth.seam_point.pixel).norm(), 1.0) << c.index;
    }
  }
}

// `joint: auto` on the tuning set's first scenes: where the true family's locator reads
// the seam within 1 px, the classifier names that family (the classifier's own error,
// apart from the locators' refusals) and never another.
TEST(RandomScenes, AutoNamesTheFamilyItsLocatorReads) {
  test::EvalOptions o;
  o.set_seed = test::kTuningSeed;
  o.per_family = kScenesPerJoint;
  const test::EvalReport r = test::evaluate(o);
  test::Classification all;
  for (const auto& [family, c] : r.classification) {
    all.readable += c.readable, all.readable_right += c.readable_right, all.readable_wrong += c.readable_wrong;
    EXPECT_EQ(c.readable_wrong, 0) << family << ": auto named another family on a frame its locator reads";
  }
  ASSERT_GT(all.readable, 0);
  EXPECT_GE(all.readable_right, 0.97 * all.readable);
}
