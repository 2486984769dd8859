// Validity on the simulator's fixed scenes (tuning frames), each frame a still (the
// pipeline reset before it): no frame without a joint is ever ok, whatever joint is
// tried; auto names the scene's family; an ok seam point within 1 px. Prints the
// confidence calibration table of docs/vision.md ("Validity").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/sim/scene.hpp"
#include "seamtrack/vision/pipeline.hpp"

using namespace seamtrack;
using vision::JointType;

namespace {

constexpr int kStills = 30;
const JointType kTried[] = {JointType::v_groove,   JointType::bevel,    JointType::butt,
                            JointType::lap,        JointType::fillet,   JointType::outside_corner,
                            JointType::multi_pass, JointType::automatic};

struct Reading {
  bool ok = false;
  JointType joint = JointType::none;
  double error_px = NAN, confidence = 0;
  std::string reason, detail;
};

// The still frames of a scene file, read as `joint`.
std::vector<Reading> read_scene(const std::string& file, JointType joint, double min_confidence) {
  const sim::Scene scene = sim::load_scene(SEAMTRACK_SOURCE_DIR "/config/scenes/" + file);
  sim::Renderer renderer(scene);
  sim::GroundTruth gt = renderer.make_ground_truth();
  vision::VisionSettings vc;
  vc.joint = joint;
  vc.min_confidence = min_confidence;
  vision::Pipeline pipeline(vc, scene.sensor);
  vision::FrameResult r = pipeline.make_result();
  cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
  std::vector<Reading> out;
  for (int k = 0; k < kStills; ++k) {
    renderer.render_frame(static_cast<std::uint64_t>(k),
                          {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt);
    pipeline.reset();
    pipeline.process(frame, r);
    Reading x;
    x.ok = r.ok(), x.joint = r.joint, x.reason = r.reason, x.confidence = r.seam.confidence;
    if (r.ok() && gt.seam_point.defined) x.error_px = (r.seam.uv - gt.seam_point.pixel).norm();
    if (r.ok()) {
      char buf[256];
      int n = std::snprintf(buf, sizeof buf, "frame %d seam (%.1f %.1f) truth (%.1f %.1f) c %.2f:", k, r.seam.uv.x(),
                            r.seam.uv.y(), gt.seam_point.pixel.x(), gt.seam_point.pixel.y(), r.seam.confidence);
      for (std::size_t i = 0; i < r.feature_count && n < 200; ++i)
        n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), " %s (%.1f %.1f)",
                           std::string(vision::to_string(r.features[i].name)).c_str(), r.features[i].uv.x(),
                           r.features[i].uv.y());
      x.detail = buf;
    }
    out.push_back(x);
  }
  return out;
}

class NoJoint : public ::testing::TestWithParam<const char*> {};

TEST_P(NoJoint, NeverOkWhateverJointIsTried) {
  for (const JointType joint : kTried) {
    int ok = 0;
    for (const Reading& x : read_scene(GetParam(), joint, vision::VisionSettings{}.min_confidence)) ok += x.ok;
    EXPECT_EQ(ok, 0) << GetParam() << " read as " << vision::to_string(joint);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, NoJoint,
                         ::testing::Values("flat.yaml", "flat_welding.yaml", "step.yaml", "step_welding.yaml"),
                         [](const auto& p) {
                           std::string n = p.param;
                           return n.substr(0, n.find('.'));
                         });

struct Family {
  const char* scene;
  JointType joint;
  bool welding = false;  // arc glow, spatter, smoke, reflections, dirt: a still has no temporal minimum
};

const Family kFamilies[] = {
    {"v_groove.yaml", JointType::v_groove}, {"v_groove_welding.yaml", JointType::v_groove, true},
    {"butt.yaml", JointType::butt},         {"butt_welding.yaml", JointType::butt, true},
    {"lap.yaml", JointType::lap},           {"lap_welding.yaml", JointType::lap, true},
    {"fillet.yaml", JointType::fillet},     {"fillet_welding.yaml", JointType::fillet, true},
};

// Every joint type tried on every family's scene: on clean scenes an ok reading (at the
// default vision.min_confidence) is within 1 px of the truth and auto names the family;
// on welding scenes (read as stills) at least 90 % of ok readings are within 1 px. Read with
// no minimum, and prints per confidence threshold the share of readings within 1 px
// (the calibration of the default).
TEST(Validity, OkMeansRightAndAutoNamesTheFamily) {
  const double min_conf = vision::VisionSettings{}.min_confidence;
  std::vector<Reading> all;
  int welding_ok = 0, welding_right = 0;
  for (const Family& f : kFamilies) {
    for (const JointType joint : kTried) {
      // A V-groove read as multi-pass is §5.2's centre foot: another seam point, not the root.
      if (joint == JointType::multi_pass && f.joint == JointType::v_groove) continue;
      int ok = 0, right = 0, named = 0;
      std::map<std::string, int> refused;
      for (Reading x : read_scene(f.scene, joint, 0.0)) {
        all.push_back(x);
        x.ok = x.ok && x.confidence >= min_conf;
        ok += x.ok;
        right += x.ok && x.error_px <= 1.0;
        named += x.ok && x.joint == f.joint;
        if (!x.ok && (joint == f.joint || joint == JointType::automatic)) ++refused[x.reason];
        if (x.ok && !(x.error_px <= 1.0)) std::printf("|   wrong: %s\n", x.detail.c_str());
      }
      std::printf("| %-22s | %-10s | %3d / %3d ok | %3d within 1 px |\n", f.scene,
                  std::string(vision::to_string(joint)).c_str(), ok, kStills, right);
      for (const auto& [why, n] : refused) std::printf("|   refused %2d: %s\n", n, why.c_str());
      if (!f.welding) {
        EXPECT_EQ(right, ok) << f.scene << " read as " << vision::to_string(joint);
        if (joint == f.joint) {
          EXPECT_GE(ok, 0.95 * kStills) << f.scene;
        }
        if (joint == JointType::automatic) {
          EXPECT_GE(named, 0.95 * kStills) << f.scene << ": auto";
        }
      } else {
        welding_ok += ok, welding_right += right;
      }
    }
  }
  // Welding stills (no temporal minimum): a known weakness, bounded (docs/vision.md "Validity").
  std::printf("welding stills: %d ok, %d within 1 px\n", welding_ok, welding_right);
  EXPECT_GE(welding_right, 0.9 * welding_ok);  // measured: 96 %
  std::printf("| confidence >= | ok readings | within 1 px |\n");
  for (const double c : {0.0, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9}) {
    int n = 0, good = 0;
    for (const Reading& x : all)
      if (x.ok && x.confidence >= c) ++n, good += x.error_px <= 1.0;
    std::printf("| %.1f | %d | %.2f %% |\n", c, n, n ? 100.0 * good / n : 0.0);
  }
}

}  // namespace

// joint: auto fixed to a family (seamd's teach): only that family is read until
// fix_joint(none) classifies again.
TEST(Validity, AutoFixedToTheTaughtFamilyReadsOnlyIt) {
  const sim::Scene scene = sim::load_scene(SEAMTRACK_SOURCE_DIR "/config/scenes/fillet.yaml");
  sim::Renderer renderer(scene);
  sim::GroundTruth gt = renderer.make_ground_truth();
  vision::VisionSettings vc;
  vc.joint = JointType::automatic;
  vision::Pipeline pipeline(vc, scene.sensor);
  vision::FrameResult r = pipeline.make_result();
  cv::Mat frame(renderer.height(), renderer.width(), CV_8UC1);
  renderer.render_frame(0, {frame.data, frame.cols, frame.rows, static_cast<std::ptrdiff_t>(frame.step)}, gt);
  const auto read = [&](JointType fixed) {
    pipeline.fix_joint(fixed);
    pipeline.reset();
    pipeline.process(frame, r);
  };
  read(JointType::none);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.joint, JointType::fillet);
  read(JointType::fillet);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.joint, JointType::fillet);
  read(JointType::butt);
  EXPECT_FALSE(r.ok() && r.joint != JointType::butt) << "a fixed family reads as another";
  EXPECT_FALSE(r.ok()) << "a fillet read as a butt";
  read(JointType::none);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.joint, JointType::fillet);
}
