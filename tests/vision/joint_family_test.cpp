// Butt, lap, fillet and outside-corner joints on the simulator (tuning scenes): the seam
// point per family definition within 0.3 px RMS on clean frames, gap and mismatch within
// 0.05 mm, and refusals of a flat plate, a raised block and the
// other families' joints.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/sim/scene.hpp"
#include "seamtrack/vision/pipeline.hpp"

using namespace seamtrack;
using vision::JointType;

namespace {

constexpr int kJointFrames = 20;
constexpr double kJointMaxRmsPx = 0.3, kJointMeasureMm = 0.05;

std::string joint_scene_yaml(const std::string& joint) {
  return "name: joint-test\nseed: 1\njoint: " + joint +
         "\npath: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}\n"
         "motion: {speed: 10, fps: 25, start: 20, lateral_drift: 1.5}\n"
         "optics: {fwhm_px: 3.0, peak: 200, read_noise: 1.0}\n";
}

struct JointCase {
  const char* name;
  JointType family;
  const char* joint;  // the simulator's joint
};

class JointFamily : public ::testing::TestWithParam<JointCase> {};

// Clean frames of a drifting seam: every frame ok, the seam point and the measurements
// the ground truth defines.
TEST_P(JointFamily, SeamPointAndMeasurements) {
  const JointCase& c = GetParam();
  const sim::Scene scene = sim::parse_scene(joint_scene_yaml(c.joint), "joint.yaml");
  sim::Renderer renderer(scene);
  sim::GroundTruth gt = renderer.make_ground_truth();
  vision::VisionSettings vc;
  vc.joint = c.family;
  vision::Pipeline pipeline(vc, scene.sensor);
  vision::FrameResult r = pipeline.make_result();
  cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
  double sum2 = 0;
  for (int k = 0; k < kJointFrames; ++k) {
    renderer.render_frame(static_cast<std::uint64_t>(k),
                          {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt);
    pipeline.process(frame, r);
    ASSERT_TRUE(r.ok()) << c.name << " frame " << k << ": " << r.reason;
    sum2 += (r.seam.uv - gt.seam_point.pixel).squaredNorm();
    if (std::isfinite(gt.gap_mm)) {
      EXPECT_NEAR(r.gap_mm, gt.gap_mm, kJointMeasureMm) << c.name << " frame " << k;
    }
    if (std::isfinite(gt.mismatch_mm)) {
      EXPECT_NEAR(r.mismatch_mm, gt.mismatch_mm, kJointMeasureMm) << c.name << " frame " << k;
    }
  }
  EXPECT_LE(std::sqrt(sum2 / kJointFrames), kJointMaxRmsPx) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Joints, JointFamily,
    ::testing::Values(
        JointCase{"butt_gap_2", JointType::butt, "{type: butt, gap: 2, thickness: 6}"},
        JointCase{"butt_gap_0_5", JointType::butt, "{type: butt, gap: 0.5, thickness: 6}"},
        JointCase{"butt_gap_3_high_low", JointType::butt, "{type: butt, gap: 3, thickness: 6, mismatch: 1}"},
        JointCase{"butt_gap_1_low_high", JointType::butt, "{type: butt, gap: 1, thickness: 6, mismatch: -0.8}"},
        JointCase{"butt_closed", JointType::butt, "{type: butt, gap: 0, thickness: 6}"},
        JointCase{"butt_backing", JointType::butt, "{type: butt, gap: 2, thickness: 4, backing: true}"},
        JointCase{"butt_backing_high_low", JointType::butt,
                  "{type: butt, gap: 1.5, thickness: 3, backing: true, mismatch: 0.6}"},
        JointCase{"lap_left_square", JointType::lap, "{type: lap, thickness: 4}"},
        JointCase{"lap_right_square", JointType::lap, "{type: lap, thickness: 3, upper_side: right}"},
        JointCase{"lap_thin", JointType::lap, "{type: lap, thickness: 1}"},
        JointCase{"fillet_90", JointType::fillet, "{type: fillet, included_angle_deg: 90}"},
        JointCase{"fillet_60", JointType::fillet, "{type: fillet, included_angle_deg: 60}"},
        JointCase{"fillet_turned", JointType::fillet, "{type: fillet, included_angle_deg: 75, rotation_deg: -20}"},
        JointCase{"fillet_135", JointType::fillet, "{type: fillet, included_angle_deg: 135}"},
        JointCase{"fillet_gap_1_5", JointType::fillet, "{type: fillet, included_angle_deg: 90, root_gap: 1.5}"},
        JointCase{"fillet_gap_turned", JointType::fillet,
                  "{type: fillet, included_angle_deg: 120, root_gap: 1, web_side: right, rotation_deg: 15}"},
        JointCase{"outside_corner_90", JointType::outside_corner, "{type: outside_corner, included_angle_deg: 90}"},
        JointCase{"outside_corner_turned", JointType::outside_corner,
                  "{type: outside_corner, included_angle_deg: 120, rotation_deg: 15}"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// No joint of the family: never ok, always a reason. A raised block has two steps back
// to one surface (not a lap or a butt), its corners are a block's (not a fillet or an
// outside corner); a flat plate has no joint; and each family refuses the others.
TEST(JointFamily, RefusesWhatIsNotTheJoint) {
  struct Refusal {
    const char* joint;
    JointType family;
  };
  const JointType mine[] = {JointType::butt, JointType::lap, JointType::fillet, JointType::outside_corner};
  std::vector<Refusal> cases;
  for (const char* j : {"{type: flat}", "{type: step, height: 6, width: 16}", "{type: step, height: 3, width: 30}"})
    for (const JointType f : mine) cases.push_back({j, f});
  cases.push_back({"{type: lap, thickness: 4}", JointType::butt});
  cases.push_back({"{type: lap, thickness: 4}", JointType::fillet});
  cases.push_back({"{type: lap, thickness: 4}", JointType::outside_corner});
  cases.push_back({"{type: butt, gap: 1.5, thickness: 6, mismatch: 0.3}", JointType::lap});
  cases.push_back({"{type: butt, gap: 0, thickness: 6}", JointType::lap});
  cases.push_back({"{type: fillet, included_angle_deg: 90}", JointType::outside_corner});
  cases.push_back({"{type: fillet, included_angle_deg: 90}", JointType::butt});
  cases.push_back({"{type: outside_corner, included_angle_deg: 90}", JointType::fillet});
  cases.push_back({"{type: outside_corner, included_angle_deg: 90}", JointType::lap});
  for (const Refusal& c : cases) {
    const sim::Scene scene = sim::parse_scene(joint_scene_yaml(c.joint), "no-joint.yaml");
    sim::Renderer renderer(scene);
    sim::GroundTruth gt = renderer.make_ground_truth();
    vision::VisionSettings vc;
    vc.joint = c.family;
    vision::Pipeline pipeline(vc, scene.sensor);
    vision::FrameResult r = pipeline.make_result();
    cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
    for (int k = 0; k < kJointFrames; k += 4) {
      renderer.render_frame(static_cast<std::uint64_t>(k),
                            {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt);
      pipeline.process(frame, r);
      EXPECT_FALSE(r.ok()) << c.joint << " as " << vision::to_string(c.family) << " frame " << k;
      EXPECT_NE(std::string(r.reason), "") << c.joint;
    }
  }
}

}  // namespace
