// V-groove family on the simulator (tuning scenes): the seam point at the middle of
// the root opening where the walls end, the measurements, and refusals of a raised
// block and a flat plate.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/sim/scene.hpp"
#include "seamtrack/vision/pipeline.hpp"

using namespace seamtrack;

namespace {

struct Groove {
  const char* name;
  double angle_deg, depth, root_gap, root_face, mismatch;
};

std::string groove_scene_yaml(const std::string& joint) {
  return "name: groove-test\nseed: 1\njoint: " + joint +
         "\npath: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}\n"
         "motion: {speed: 10, fps: 25, start: 20, lateral_drift: 1.5}\n"
         "optics: {fwhm_px: 3.0, peak: 200, read_noise: 1.0}\n";
}

std::string v_groove_joint(const Groove& g) {
  return "{type: v_groove, included_angle_deg: " + std::to_string(g.angle_deg) + ", depth: " + std::to_string(g.depth) +
         ", root_gap: " + std::to_string(g.root_gap) + ", root_face: " + std::to_string(g.root_face) +
         ", mismatch: " + std::to_string(g.mismatch) + "}";
}

constexpr int kGrooveFrames = 20;

class GrooveFamily : public ::testing::TestWithParam<Groove> {};

TEST_P(GrooveFamily, SeamAtTheRootOpeningAndMeasurements) {
  const Groove& g = GetParam();
  const sim::Scene scene = sim::parse_scene(groove_scene_yaml(v_groove_joint(g)), "groove.yaml");
  sim::Renderer renderer(scene);
  sim::GroundTruth gt = renderer.make_ground_truth();
  vision::Pipeline pipeline({}, scene.sensor);
  vision::FrameResult r = pipeline.make_result();
  cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
  // The cross-section in the laser plane (square to the seam): opening, top width.
  const double wall = g.depth - g.root_face;
  const double width = g.root_gap + 2 * wall * std::tan(g.angle_deg * M_PI / 360);
  double sum2 = 0;
  int n = 0;
  for (int k = 0; k < kGrooveFrames; ++k) {
    renderer.render_frame(static_cast<std::uint64_t>(k),
                          {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt);
    pipeline.process(frame, r);
    ASSERT_TRUE(r.ok()) << g.name << " frame " << k << ": " << r.reason;
    const double e = (r.seam.uv - gt.seam_point.pixel).norm();
    sum2 += e * e, ++n;
    EXPECT_NEAR(r.gap_mm, g.root_gap, 0.05) << g.name << " frame " << k;
    EXPECT_NEAR(r.width_mm, width, 0.05) << g.name << " frame " << k;
    EXPECT_NEAR(r.mismatch_mm, g.mismatch, 0.05) << g.name << " frame " << k;
  }
  EXPECT_LE(std::sqrt(sum2 / n), 0.3) << g.name;
}

INSTANTIATE_TEST_SUITE_P(
    Grooves, GrooveFamily,
    ::testing::Values(Groove{"closed_60", 60, 8, 0, 0, 0}, Groove{"opening_2_face_1_5", 60, 8, 2, 1.5, 0},
                      Groove{"opening_0_3", 60, 8, 0.3, 0, 0}, Groove{"opening_3_face_2", 60, 8, 3, 2, 0},
                      Groove{"opening_1_face_2_high_low", 60, 8, 1, 2, 1},
                      Groove{"closed_face_1_high_low_0_3", 60, 8, 0, 1, 0.3},
                      Groove{"closed_face_1_low_high", 60, 8, 0, 1, -1}, Groove{"shallow_80_6", 80, 6, 0, 0, 0},
                      Groove{"shallow_100_5_opening_2", 100, 5, 2, 1, 0}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// A raised block (convex) and a flat plate are no groove: never ok, with a reason.
TEST(GrooveFamily, RaisedBlockAndFlatPlateRefused) {
  for (const char* joint :
       {"{type: step, height: 6, width: 16}", "{type: step, height: 2, width: 30}", "{type: flat}"}) {
    const sim::Scene scene = sim::parse_scene(groove_scene_yaml(joint), "no-groove.yaml");
    sim::Renderer renderer(scene);
    sim::GroundTruth gt = renderer.make_ground_truth();
    for (const vision::JointType type : {vision::JointType::v_groove, vision::JointType::bevel}) {
      vision::VisionSettings vc;
      vc.joint = type;
      vision::Pipeline pipeline(vc, scene.sensor);
      vision::FrameResult r = pipeline.make_result();
      cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
      for (int k = 0; k < kGrooveFrames; ++k) {
        renderer.render_frame(static_cast<std::uint64_t>(k),
                              {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt);
        pipeline.process(frame, r);
        EXPECT_FALSE(r.ok()) << joint << " as " << vision::to_string(type) << " frame " << k;
        EXPECT_NE(std::string(r.reason), "") << joint;
      }
    }
  }
}

}  // namespace
