// The multi-pass locator on random simulator scenes of the tuning set: the (32) centre
// foot and the area on clean scenes, and no multi-pass read on a flat plate or a raised
// block.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include <opencv2/core.hpp>

#include "random_eval.hpp"
#include "seamtrack/sim/random_scene.hpp"
#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/vision/pipeline.hpp"

using namespace seamtrack;

namespace {

constexpr std::uint64_t kTuningSeed = 1;
constexpr std::uint64_t kFirstIndex = 500000;  // clear of the evaluation tool's indices
constexpr int kScenes = 30, kNegativeScenes = 15;

// The extractor as the random evaluation runs it.
vision::FrameResult run(const sim::Scene& scene, sim::GroundTruth& gt) {
  sim::Renderer renderer(scene);
  gt = renderer.make_ground_truth();
  cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
  renderer.render_frame(0, {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt);
  vision::Pipeline p(test::still_settings(vision::JointType::multi_pass, scene), scene.sensor);
  vision::FrameResult r = p.make_result();
  p.process(frame, r);
  return r;
}

}  // namespace

// Clean scenes: most read, every read centre foot within 4 px (RMS 1.5 px), area within 5 % RMS.
TEST(MultiPass, CleanRandomScenes) {
  constexpr double kMaxPx = 4, kMaxRmsPx = 1.5, kMaxAreaRms = 0.05, kMinDetected = 0.8;
  sim::RandomSceneOptions o;
  o.joint = sim::JointType::multi_pass;
  o.disturbances = false;
  int ok = 0;
  double sum2 = 0, area2 = 0;
  for (int k = 0; k < kScenes; ++k) {
    sim::GroundTruth gt;
    const vision::FrameResult r = run(sim::random_scene(kTuningSeed, kFirstIndex + k, o), gt);
    if (!r.ok()) continue;
    ++ok;
    const double e = (r.seam.uv - gt.seam_point.pixel).norm();
    EXPECT_LE(e, kMaxPx) << "scene " << k;
    sum2 += e * e;
    const double a = (r.area_mm2 - gt.area_mm2) / gt.area_mm2;
    area2 += a * a;
    EXPECT_TRUE(std::isnan(r.gap_mm)) << "scene " << k << ": a multi-pass groove has no gap";
  }
  EXPECT_GE(ok, kMinDetected * kScenes);
  ASSERT_GT(ok, 0);
  EXPECT_LE(std::sqrt(sum2 / ok), kMaxRmsPx);
  EXPECT_LE(std::sqrt(area2 / ok), kMaxAreaRms);
}

// A flat plate or a raised block, clean or disturbed, is never a multi-pass groove.
TEST(MultiPass, NoJointRefused) {
  for (const auto joint : {sim::JointType::flat, sim::JointType::step})
    for (const bool disturbed : {false, true}) {
      sim::RandomSceneOptions o;
      o.joint = joint;
      o.disturbances = disturbed;
      for (int k = 0; k < kNegativeScenes; ++k) {
        sim::GroundTruth gt;
        const vision::FrameResult r = run(sim::random_scene(kTuningSeed, kFirstIndex + k, o), gt);
        EXPECT_FALSE(r.ok()) << sim::to_string(joint) << (disturbed ? " disturbed" : " clean") << " scene " << k
                             << " read as multi-pass at (" << r.seam.uv.x() << ", " << r.seam.uv.y() << ")";
      }
    }
}
