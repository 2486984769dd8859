// Accuracy against the simulator's ground truth: per joint type and disturbance
// level, over a drifting sequence. Prints the table of docs/results/vision-accuracy.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <opencv2/core.hpp>

#include "ground_truth_checks.hpp"
#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/sim/scene.hpp"
#include "seamtrack/vision/pipeline.hpp"
#include "sim_frames.hpp"

using namespace seamtrack;
using test::Disturbance;
using vision::JointType;

namespace {

struct Stats {
  int frames = 0, visible = 0, detected = 0, false_features = 0;
  double sum2 = 0, max = 0, sum2_mm = 0, du = 0, dv = 0;
  int n = 0;
  double rms() const { return n ? std::sqrt(sum2 / n) : NAN; }
  double rms_mm() const { return n ? std::sqrt(sum2_mm / n) : NAN; }
};

Stats run_scene(const sim::Scene& scene, JointType joint, const char* label, int frames,
                vision::VisionMethod method = vision::VisionMethod::automatic,
                const vision::StripeSettings& stripe = {}) {
  sim::Renderer renderer(scene);
  sim::GroundTruth gt = renderer.make_ground_truth();
  vision::VisionSettings vc;
  vc.joint = joint;
  vc.method = method;
  vc.stripe = stripe;
  vision::Pipeline pipeline(vc, scene.sensor);
  vision::FrameResult r = pipeline.make_result();
  cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
  Stats s;
  const bool verbose = std::getenv("SEAMTRACK_VISION_VERBOSE") != nullptr;
  for (int k = 0; k < frames; ++k) {
    const auto st =
        renderer.render_frame(static_cast<std::uint64_t>(k),
                              {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt);
    EXPECT_EQ(st, sim::RenderStatus::ok);
    pipeline.process(frame, r);
    ++s.frames;
    const auto& sp = gt.seam_point;
    // The seam point itself may be unlit (a gap, a hidden corner, the centre foot): the frame counts as
    // "stripe visible" when the renderer drew the stripe over the joint.
    const bool visible = test::seam_lit(gt);
    if (!visible) {
      s.false_features += r.ok();
      continue;
    }
    ++s.visible;
    const double e = r.ok() ? (r.seam.uv - sp.pixel).norm() : NAN;
    if (verbose && !(e < 0.5))  // SEAMTRACK_VISION_VERBOSE=1: the frames that miss, for diagnosis
      std::printf("  frame %d: %s %s seam (%.2f, %.2f) truth (%.2f, %.2f) error %.2f px\n", k,
                  std::string(vision::to_string(r.status)).c_str(), r.reason, r.seam.uv.x(), r.seam.uv.y(),
                  sp.pixel.x(), sp.pixel.y(), e);
    if (!r.ok()) continue;
    ++s.detected;
    s.du += r.seam.uv.x() - sp.pixel.x(), s.dv += r.seam.uv.y() - sp.pixel.y();
    s.sum2 += e * e, s.max = std::max(s.max, e), ++s.n;
    const double emm = (r.seam.xyz - sp.camera).norm();
    s.sum2_mm += emm * emm;
  }
  std::printf("| %-10s | %-22s | %-17s | %4d | %4d | %5.1f %% | %6.3f | %6.3f | %7.4f |\n",
              std::string(vision::to_string(joint)).c_str(), label, std::string(vision::to_string(method)).c_str(),
              s.frames, s.visible, s.visible ? 100.0 * s.detected / s.visible : 0.0, s.rms(), s.max, s.rms_mm());
  if (stripe.centre != vision::StripeSettings{}.centre)
    std::printf("  (crossings, skew %.1f) mean error (%.2f, %.2f) px\n", stripe.skew, s.du / s.n, s.dv / s.n);
  return s;
}

Stats run(JointType joint, Disturbance d, int frames, vision::VisionMethod method = vision::VisionMethod::automatic,
          const vision::StripeSettings& stripe = {}) {
  return run_scene(sim::parse_scene(test::scene_yaml(joint, d), "vision-test.yaml"), joint, test::to_string(d), frames,
                   method, stripe);
}

constexpr int kFrames = 60;

}  // namespace

class Accuracy : public ::testing::TestWithParam<JointType> {};

TEST_P(Accuracy, CleanFrames) {
  const Stats s = run(GetParam(), Disturbance::clean, kFrames);
  ASSERT_GT(s.visible, kFrames / 2);
  EXPECT_GE(s.detected, 0.99 * s.visible);
  EXPECT_LE(s.rms(), 0.3);
  EXPECT_LE(s.max, 1.0);
  EXPECT_LE(s.rms_mm(), 0.05);
  EXPECT_EQ(s.false_features, 0);
}

TEST_P(Accuracy, ArcSpatterReflections) {
  const Stats s = run(GetParam(), Disturbance::welding, kFrames);
  ASSERT_GT(s.visible, kFrames / 2);
  EXPECT_GE(s.detected, 0.99 * s.visible);
  EXPECT_LE(s.rms(), 1.0);
  EXPECT_EQ(s.false_features, 0);
}

INSTANTIATE_TEST_SUITE_P(Joints, Accuracy,
                         ::testing::Values(JointType::v_groove, JointType::butt, JointType::lap, JointType::fillet,
                                           JointType::multi_pass),
                         [](const auto& param_info) {
                           std::string n(vision::to_string(param_info.param));
                           for (auto& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

// The simulator's welding scene: arc, spatter, reflections, and also smoke, dirt,
// speckle, a background gradient and shot noise, over 200 frames.
TEST(Accuracy, VGrooveWeldingScene) {
  const sim::Scene scene = sim::load_scene(SEAMTRACK_SOURCE_DIR "/config/scenes/v_groove_welding.yaml");
  const Stats s = run_scene(scene, JointType::v_groove, "v_groove_welding.yaml", 200);
  ASSERT_GT(s.visible, 150);
  EXPECT_GE(s.detected, 0.99 * s.visible);
  EXPECT_LE(s.rms(), 1.0);
  EXPECT_EQ(s.false_features, 0);
}

TEST(Accuracy, GeometricCentreOnAVGroove) {
  const Stats s = run(JointType::v_groove, Disturbance::clean, kFrames, vision::VisionMethod::geometric_centre);
  EXPECT_GE(s.detected, 0.99 * s.visible);
  EXPECT_LE(s.rms(), 0.5);
}

TEST(Accuracy, RealisticOptics) {
  // Not an accuracy target: the realistic preset (speckle, wide skewed stripe, ghost).
  // The V-groove must still be found; the fillet is printed only (docs/results/vision-accuracy.md).
  const Stats v = run(JointType::v_groove, Disturbance::realistic, kFrames);
  EXPECT_GE(v.detected, 0.9 * v.visible);
  EXPECT_LE(v.rms(), 4.0);
  run(JointType::fillet, Disturbance::realistic, kFrames);
  // The crossings centre with the preset's skew (1.7) on every column, Steger off: a
  // column cut through a skewed stripe is skewed in the same ratio, steep or not, and
  // Steger's symmetric ridge point takes the tail (docs/vision.md).
  vision::StripeSettings crossings;
  crossings.centre = vision::StripeCentre::crossings;
  crossings.skew = 1.7;
  crossings.steger = false;
  const Stats c = run(JointType::v_groove, Disturbance::realistic, kFrames, vision::VisionMethod::automatic, crossings);
  EXPECT_GE(c.detected, 0.99 * c.visible);
  EXPECT_LE(c.rms(), 1.0);
  EXPECT_LT(c.rms(), 0.5 * v.rms());
  run(JointType::fillet, Disturbance::realistic, kFrames, vision::VisionMethod::automatic, crossings);
}

TEST(Accuracy, VGrooveTopWidthAreaAndMismatch) {
  // 60 deg, 8 mm deep, aligned plates, closed root: gap 0, top width
  // 2 * 8 * tan(30 deg) = 9.238 mm, cross-section 0.5 * 9.238 * 8 = 36.95 mm^2, mismatch 0.
  const sim::Scene scene = sim::parse_scene(test::scene_yaml(JointType::v_groove, Disturbance::clean), "v.yaml");
  sim::Renderer renderer(scene);
  sim::GroundTruth gt = renderer.make_ground_truth();
  vision::Pipeline pipeline({}, scene.sensor);
  vision::FrameResult r = pipeline.make_result();
  cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
  for (int k = 0; k < 10; ++k) {
    renderer.render_frame(static_cast<std::uint64_t>(k),
                          {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt);
    pipeline.process(frame, r);
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_NEAR(r.gap_mm, 0, 0.05);
    EXPECT_NEAR(r.width_mm, 2 * 8 * std::tan(M_PI / 6), 0.05);
    EXPECT_NEAR(r.area_mm2, 8 * 8 * std::tan(M_PI / 6), 0.4);
    EXPECT_NEAR(r.mismatch_mm, 0, 0.05);
  }
}

// Under arc light the first frame after reset() has no previous frame for the
// temporal minimum (20): with preprocess.arc_light it is reported unvetted, never
// ok; the frames after it are ok again, and so after the next reset().
TEST(Accuracy, FirstFrameAfterResetUnderArcLightIsNotOk) {
  const sim::Scene scene =
      sim::parse_scene(test::scene_yaml(JointType::multi_pass, Disturbance::welding), "vision-test.yaml");
  sim::Renderer renderer(scene);
  sim::GroundTruth gt = renderer.make_ground_truth();
  cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
  auto render = [&](int k) {
    renderer.render_frame(static_cast<std::uint64_t>(k),
                          {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt);
  };
  for (const bool arc_light : {false, true}) {
    vision::VisionSettings vc;
    vc.joint = JointType::multi_pass;
    vc.preprocess.arc_light = arc_light;
    vision::Pipeline pipeline(vc, scene.sensor);
    vision::FrameResult r = pipeline.make_result();
    for (int k = 0; k < 8; ++k) {
      if (k == 5) pipeline.reset();
      render(k);
      pipeline.process(frame, r);
      const bool first = k == 0 || k == 5;
      if (arc_light && first) {
        EXPECT_EQ(r.status, vision::Status::unvetted) << "frame " << k;
        EXPECT_EQ(r.feature_count, 0u);
        EXPECT_FALSE(r.ok());
      } else {
        EXPECT_TRUE(r.ok()) << "frame " << k << " arc_light " << arc_light << ": " << r.reason;
      }
    }
  }
}
