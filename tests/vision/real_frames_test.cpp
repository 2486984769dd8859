// Regression over the real pre-arc frames of ../shared/data/real-stripes (not part of
// the product: read from SEAMTRACK_REAL_STRIPES_DIR, skipped when absent). Truth: the
// data's README (positions along u, "u~"), read in docs/vision.md ("Real frames"). Every
// frame is tried with every joint type and with auto: a reading reported ok must put
// the seam point at one of the frame's joints; the listed readings must be found.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "seamtrack/config/config.hpp"
#include "seamtrack/vision/pipeline.hpp"

using namespace seamtrack;
using namespace seamtrack::vision;
using vision::JointType;

namespace {

constexpr double kTol = 10;  // the README gives "u~" positions on 1536 px frames

struct Frame {
  const char* name;
  std::vector<double> joints_u;        // where the frame's joints are (the README); empty: none
  std::vector<JointType> must_find;    // readings that must be ok (at one of joints_u)
  JointType family = JointType::none;  // what auto must report when it is ok (none: not checked)
};

const JointType kTried[] = {JointType::v_groove,   JointType::bevel,    JointType::butt,
                            JointType::lap,        JointType::fillet,   JointType::outside_corner,
                            JointType::multi_pass, JointType::automatic};

const Frame kFrames[] = {
    {"test100", {1126}, {JointType::lap, JointType::automatic}, JointType::lap},
    {"test101", {1126}, {}},  // vertical flip of test100: the valley becomes a ridge
    {"test102", {465, 1052}, {}},
    {"test102_1", {820}, {JointType::v_groove, JointType::automatic}, JointType::v_groove},  // rounded V
    {"test102_blob83b3078", {}, {}},                                                         // no crisp joint
    {"test103", {}, {}},                                                                     // flat, dark band
    {"test104", {910}, {JointType::outside_corner}},                                         // outside corner
    {"test104_blob0fe22c8", {297, 1121}, {JointType::fillet, JointType::automatic}, JointType::fillet},
    {"test105", {451}, {JointType::lap, JointType::automatic}, JointType::lap},
    {"test105_2", {896}, {JointType::outside_corner}},  // outside corner; a dim dropout at 1174-1194 is no joint
    {"test105_3", {416}, {JointType::lap, JointType::automatic}, JointType::lap},
    {"test105_4", {276, 1230}, {JointType::fillet, JointType::automatic}, JointType::fillet},
    {"test105_5", {605}, {}},  // curved member
    {"test107", {629}, {JointType::fillet, JointType::v_groove, JointType::automatic}, JointType::fillet},
    // single bevel, square side at 1198; 1176: the notch's centre, multi-pass's point (§5.2)
    // auto: the butt's closed-seam reading of the notch (1184) explains it as well: refused
    {"test108", {1198, 1176}, {JointType::v_groove, JointType::bevel}, JointType::bevel},
    {"test108_blob0557b66", {685}, {}},
    {"test2", {577}, {JointType::lap, JointType::automatic}, JointType::lap},
    {"test3", {1535 - 577}, {JointType::lap, JointType::automatic}, JointType::lap},  // 180 deg copy of test2
    {"test4", {672, 1230}, {}},
    {"test5", {605, 952}, {}},
};

class RealFrames : public ::testing::TestWithParam<Frame> {};

TEST_P(RealFrames, EveryJointTypeRightOrRefused) {
  const std::filesystem::path dir = SEAMTRACK_REAL_STRIPES_DIR;
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is absent (real frames are not shipped)";
  const Frame& f = GetParam();
  const cv::Mat img = cv::imread((dir / (std::string("mysunny_") + f.name + ".png")).string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty()) << f.name;
  const config::Config base = config::load_config(SEAMTRACK_SOURCE_DIR "/config/real-stripes.yaml");
  for (const JointType joint : kTried) {
    VisionSettings vc = base.vision;
    vc.joint = joint;
    Pipeline p(vc, base.sensor);
    FrameResult r = p.make_result();
    p.process(img, r);
    const std::string what = std::string(f.name) + " as " + std::string(to_string(joint));
    bool must = false;
    for (const JointType j : f.must_find) must = must || j == joint;
    if (!r.ok()) {
      EXPECT_FALSE(must) << what << ": " << to_string(r.status) << ": " << r.reason;
      EXPECT_EQ(r.feature_count, 0u) << what;
      continue;
    }
    bool at_joint = false;
    for (const double u : f.joints_u) at_joint = at_joint || std::abs(r.seam.uv.x() - u) <= kTol;
    EXPECT_TRUE(at_joint) << what << ": ok with the seam at u " << r.seam.uv.x() << ", no joint there";
    EXPECT_GE(r.seam.confidence, vc.min_confidence) << what;
    if (joint == JointType::automatic && f.family != JointType::none) {
      EXPECT_EQ(r.joint, f.family) << what << ": classified " << to_string(r.joint);
    }
  }
}

std::string frame_name(const ::testing::TestParamInfo<Frame>& p) { return p.param.name; }

INSTANTIATE_TEST_SUITE_P(Readme, RealFrames, ::testing::ValuesIn(kFrames), frame_name);

}  // namespace
