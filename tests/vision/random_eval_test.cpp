// The extractor on the first scenes of the evaluation set (random joints, parameters,
// optics and welding light): the bounds docs/results/vision-accuracy.md reports.
#include <gtest/gtest.h>

#include "random_eval.hpp"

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

}  // namespace

TEST(RandomScenes, NoJointIsNeverOk) {
  for (const auto& [family, s] : report().negatives) {
    EXPECT_GT(s.frames, 0) << family;
    EXPECT_EQ(s.false_ok, 0) << family << " reported on a frame without a joint";
  }
}

TEST(RandomScenes, EveryJointIsFoundOrRefused) {
  test::print_markdown(report(), stdout);
  EXPECT_TRUE(report().unsupported.empty()) << "a simulated family the extractor does not read";
  for (const auto& [key, s] : report().by_joint) {
    const std::string what = key.first + ", " + key.second;
    ASSERT_GT(s.visible, 0) << what;
    EXPECT_EQ(s.false_ok, 0) << what;
  }
}
