// Regression over the real pre-arc frames of ../shared/data/real-stripes (not part of
// the product: read from SEAMTRACK_REAL_STRIPES_DIR, skipped when absent). Truth: the
// data's README (positions along u, "u~"); docs/results/vision-accuracy.md ("Real
// frames") lists per frame what is reported and which --joint is used.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "seamtrack/config/config.hpp"
#include "seamtrack/vision/pipeline.hpp"

using namespace seamtrack;
using namespace seamtrack::vision;
using vision::JointType;

namespace {

enum class Expect {
  at,     // ok, the checked feature within tol of u
  refuse  // must be "ok": false (no joint there)
};

struct Case {
  const char* frame;
  JointType joint;
  Expect expect;
  FeatureName checked;  // lap: the step's edge (the root is inferred through the dummy calibration)
  double u;             // README position
  double tol;
};

constexpr double kTol = 8;  // the README gives "u~" positions on 1536 px frames

const Case kCases[] = {
    {"test100", JointType::lap, Expect::at, FeatureName::edge, 1126, kTol},
    {"test101", JointType::lap, Expect::at, FeatureName::edge, 1126, kTol},  // vertical flip of test100
    {"test102", JointType::butt, Expect::at, FeatureName::left_edge, 1047, 5},
    {"test102", JointType::butt, Expect::at, FeatureName::right_edge, 1057, 5},
    {"test102_1", JointType::v_groove, Expect::at, FeatureName::root, 820, kTol},           // rounded V: scanned root
    {"test102_blob83b3078", JointType::v_groove, Expect::refuse, FeatureName::root, 0, 0},  // no crisp joint
    {"test103", JointType::butt, Expect::refuse, FeatureName::root, 0, 0},
    {"test104", JointType::outside_corner, Expect::at, FeatureName::root, 910, kTol},  // convex: README
    {"test104_blob0fe22c8", JointType::fillet, Expect::at, FeatureName::root, 1121, kTol},
    {"test105", JointType::lap, Expect::at, FeatureName::edge, 451, kTol},
    {"test105_2", JointType::outside_corner, Expect::at, FeatureName::root, 896, kTol},  // convex: README
    {"test105_3", JointType::lap, Expect::at, FeatureName::edge, 416, kTol},
    {"test105_4", JointType::fillet, Expect::at, FeatureName::root, 276, kTol},
    {"test105_5", JointType::fillet, Expect::at, FeatureName::root, 605, kTol},
    {"test107", JointType::fillet, Expect::at, FeatureName::root, 629, kTol},
    {"test108", JointType::v_groove, Expect::at, FeatureName::root, 1198, kTol},  // single bevel, square right side
    {"test108_blob0557b66", JointType::lap, Expect::at, FeatureName::edge, 685, kTol},
    {"test2", JointType::lap, Expect::at, FeatureName::edge, 577, kTol},
    {"test3", JointType::lap, Expect::at, FeatureName::edge, 1535 - 577, kTol},  // 180 deg copy of test2
    {"test4", JointType::lap, Expect::at, FeatureName::edge, 672, kTol},
    {"test5", JointType::lap, Expect::at, FeatureName::edge, 605, kTol},
};

class RealFrames : public ::testing::TestWithParam<Case> {};

TEST_P(RealFrames, FeatureWhereTheReadmeSaysOrRefused) {
  const std::filesystem::path dir = SEAMTRACK_REAL_STRIPES_DIR;
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is absent (real frames are not shipped)";
  const Case& c = GetParam();
  const cv::Mat img = cv::imread((dir / (std::string("mysunny_") + c.frame + ".png")).string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty()) << c.frame;
  config::Config cfg = config::load_config(SEAMTRACK_SOURCE_DIR "/config/real-stripes.yaml");
  cfg.vision.joint = c.joint;
  Pipeline p(cfg.vision, cfg.sensor);
  FrameResult r = p.make_result();
  p.process(img, r);
  if (c.expect == Expect::refuse) {
    EXPECT_FALSE(r.ok()) << c.frame << ": reported a feature on a frame without the joint";
    EXPECT_EQ(r.feature_count, 0u);
    return;
  }
  ASSERT_TRUE(r.ok()) << c.frame << ": " << to_string(r.status) << ": " << r.reason;
  const Feature* f = r.find(c.checked);
  ASSERT_NE(f, nullptr) << c.frame;
  EXPECT_NEAR(f->uv.x(), c.u, c.tol) << c.frame;
}

std::string case_name(const ::testing::TestParamInfo<Case>& p) {
  std::string n = p.param.frame;
  if (p.index == 3) n += "_right";  // test102 is checked at both edges
  return n;
}

INSTANTIATE_TEST_SUITE_P(Readme, RealFrames, ::testing::ValuesIn(kCases), case_name);

}  // namespace
