// No allocation per frame after warm-up, over 1000 simulator frames, and
// deterministic results.
#include <gtest/gtest.h>

#include <vector>

#include <opencv2/core.hpp>

#include "../support/alloc_counter.hpp"
#include "seamtrack/sim/random_scene.hpp"
#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/sim/scene.hpp"
#include "seamtrack/vision/pipeline.hpp"
#include "sim_frames.hpp"

using namespace seamtrack;

TEST(PipelineSim, NoAllocationOver1000FramesAndDeterministic) {
  // The third pass: the crossings centre and arc light (docs/vision.md).
  for (int pass = 0; pass < 3; ++pass) {
    const auto method = pass == 1 ? vision::VisionMethod::geometric_centre : vision::VisionMethod::second_difference;
    const sim::Scene scene =
        sim::parse_scene(test::scene_yaml(vision::JointType::v_groove, test::Disturbance::welding), "vision-test.yaml");
    sim::Renderer renderer(scene);
    sim::GroundTruth gt = renderer.make_ground_truth();
    std::vector<cv::Mat> frames;
    for (int k = 0; k < 50; ++k) {
      frames.emplace_back(renderer.height(), renderer.width(), CV_8UC1);
      cv::Mat& f = frames.back();
      renderer.render_frame(static_cast<std::uint64_t>(k),
                            {f.data, f.cols, f.rows, static_cast<std::ptrdiff_t>(f.step)}, gt);
    }
    vision::VisionSettings vc;
    vc.method = method;
    if (pass == 2)
      vc.stripe.centre = vision::StripeCentre::crossings, vc.stripe.skew = 1.3, vc.preprocess.arc_light = true;
    vision::Pipeline a(vc, scene.sensor), b(vc, scene.sensor);
    vision::FrameResult ra = a.make_result(), rb = b.make_result();
    a.process(frames[0], ra);  // warm-up
    std::size_t allocations = 0;
    int ok = 0;
    {
      test::AllocationScope scope;
      for (int i = 0; i < 1000; ++i) {
        a.process(frames[static_cast<std::size_t>(i % 50)], ra);
        ok += ra.ok();
      }
      allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0u) << pass;
    EXPECT_GT(ok, 900) << pass;
    // Same frames in the same order: the same results, bit for bit.
    b.process(frames[0], rb);
    for (int i = 0; i < 1000; ++i) b.process(frames[static_cast<std::size_t>(i % 50)], rb);
    EXPECT_EQ(ra.status, rb.status);
    EXPECT_EQ(ra.seam.uv, rb.seam.uv);
    EXPECT_EQ(ra.feature_count, rb.feature_count);
  }
}

// Every family's locator and `joint: auto` (the classifier runs them all) on random
// tuning-set stills, reset between them: no allocation.
TEST(PipelineSim, NoAllocationInAnyFamilyOrAuto) {
  constexpr int kRandomScenes = 24;
  constexpr std::uint64_t kSeed = 1, kFirst = 700000;  // tuning set
  std::vector<cv::Mat> frames;
  geometry::SensorSettings sensor;
  for (int k = 0; k < kRandomScenes; ++k) {
    const sim::Scene scene = sim::random_scene(kSeed, kFirst + static_cast<std::uint64_t>(k));
    sensor = scene.sensor;
    sim::Renderer renderer(scene);
    sim::GroundTruth gt = renderer.make_ground_truth();
    frames.emplace_back(renderer.height(), renderer.width(), CV_8UC1);
    cv::Mat& f = frames.back();
    renderer.render_frame(0, {f.data, f.cols, f.rows, static_cast<std::ptrdiff_t>(f.step)}, gt);
  }
  for (const auto joint : {vision::JointType::v_groove, vision::JointType::bevel, vision::JointType::butt,
                           vision::JointType::lap, vision::JointType::fillet, vision::JointType::outside_corner,
                           vision::JointType::multi_pass, vision::JointType::automatic}) {
    vision::VisionSettings vc;
    vc.joint = joint;
    vision::Pipeline p(vc, sensor);
    vision::FrameResult r = p.make_result();
    p.process(frames[0], r);  // warm-up
    std::size_t allocations = 0;
    {
      test::AllocationScope scope;
      for (const auto& f : frames) {
        p.reset();
        p.process(f, r);
      }
      allocations = scope.count();
    }
    EXPECT_EQ(allocations, 0u) << vision::to_string(joint);
  }
}
