// The stripe skew measured on rendered realistic-optics frames (no ground truth
// used by the measurement) against the scene's configured optics skew.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/core.hpp>

#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/sim/scene.hpp"
#include "seamtrack/vision/stripe_profile.hpp"
#include "sim_frames.hpp"

using namespace seamtrack;

namespace {

vision::SkewSummary measure(double skew, double smooth_sigma, int frames = 20) {
  std::string y = test::scene_yaml(vision::JointType::v_groove, test::Disturbance::realistic);
  const std::string preset = "optics: {preset: realistic}";
  y.replace(y.find(preset), preset.size(), "optics: {preset: realistic, skew: " + std::to_string(skew) + "}");
  const sim::Scene scene = sim::parse_scene(y, "stripe-profile-test");
  sim::Renderer renderer(scene);
  sim::GroundTruth gt = renderer.make_ground_truth();
  vision::VisionSettings vc;
  vision::Pipeline pipeline(vc, scene.sensor);
  vision::FrameResult r = pipeline.make_result();
  vision::StripeProfileMeter meter(smooth_sigma);
  cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
  for (int k = 0; k < frames; ++k) {
    EXPECT_EQ(renderer.render_frame(static_cast<std::uint64_t>(k),
                                    {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt),
              sim::RenderStatus::ok);
    pipeline.process(frame, r);
    meter.add(vision::view_of(frame), r);
  }
  return meter.summary();
}

}  // namespace

// The raw profile (no smoothing): a Gaussian filter adds its variance to both
// flanks and pulls the ratio towards 1 (1.7 measures 1.47 at the extractor's 1.2 px).
TEST(StripeProfileSim, MeasuredSkewMatchesTheConfiguredOptics) {
  for (const double skew : {1.0, 1.7}) {
    const auto s = measure(skew, 0.0);
    std::printf("configured skew %.2f: measured %.3f, spread %.3f, %d columns over %d frames\n", skew, s.median,
                s.spread, s.columns, s.frames);
    EXPECT_NEAR(s.median, skew, 0.1) << "configured skew " << skew;
    EXPECT_GT(s.columns, 1000);
    EXPECT_EQ(s.frames, 20);
  }
}
