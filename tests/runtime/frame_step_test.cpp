#include <gtest/gtest.h>

#include "seamtrack/config/config.hpp"
#include "seamtrack/runtime/frame_step.hpp"

namespace seamtrack::runtime {
namespace {

TEST(FramePeriod, TheDevicesRateWinsOverTheRequestedOne) {
  // A camera that kept 30 fps when 60 were asked: the servo steps every 33.3 ms.
  EXPECT_DOUBLE_EQ(FrameStep::frame_period_s(60, 30), 1.0 / 30);
  EXPECT_DOUBLE_EQ(FrameStep::frame_period_s(0, 59.94), 1.0 / 59.94);
}

TEST(FramePeriod, RequestedRateWhenTheDeviceGivesNone) {
  EXPECT_DOUBLE_EQ(FrameStep::frame_period_s(50, 0), 1.0 / 50);
  EXPECT_DOUBLE_EQ(FrameStep::frame_period_s(0, 0), 1.0 / 25) << "the documented fallback";
}

TEST(FramePeriod, LiveSettingsCarryItWithTheControlSection) {
  config::Config c;
  c.capture.fps = 60;
  c.control.servo.speed_mm_s = 7;
  c.control.limits.max_step_mm = 0.3;
  const LiveSettings a = FrameStep::live_settings(c);
  EXPECT_DOUBLE_EQ(a.servo.period_s, 1.0 / 60);
  const LiveSettings b = FrameStep::live_settings(c, 30);
  EXPECT_DOUBLE_EQ(b.servo.period_s, 1.0 / 30);
  EXPECT_DOUBLE_EQ(b.servo.speed_mm_s, 7);
  EXPECT_DOUBLE_EQ(b.limits.max_step_mm, 0.3);
}

// joint: auto at teach time: the family the teach frames name is kept for the pass;
// a start read as two families is no stable feature.
FrameInput teach_frame(vision::JointType joint) {
  FrameInput in;
  in.state = TrackerState::teach;
  in.feature = true;
  in.pixel = {400, 300};
  in.joint = joint;
  return in;
}

TEST(Teach, TheTeachFramesFamilyIsKept) {
  config::Config c;
  c.control.teach_frames = 3;
  FrameStep s(c);
  s.begin_teach();
  const FrameInput in = teach_frame(vision::JointType::fillet);
  EXPECT_EQ(s.decide(in).decision, FrameDecision::teaching);
  EXPECT_EQ(s.decide(in).decision, FrameDecision::teaching);
  EXPECT_EQ(s.decide(in).decision, FrameDecision::taught);
  EXPECT_EQ(s.taught_joint(), vision::JointType::fillet);
  s.begin_teach();
  EXPECT_EQ(s.taught_joint(), vision::JointType::none);
}

TEST(Teach, FailsWhenTheTeachFramesNameTwoFamilies) {
  config::Config c;
  c.control.teach_frames = 3;
  FrameStep s(c);
  s.begin_teach();
  EXPECT_EQ(s.decide(teach_frame(vision::JointType::fillet)).decision, FrameDecision::teaching);
  EXPECT_EQ(s.decide(teach_frame(vision::JointType::lap)).decision, FrameDecision::teach_failed);
}

}  // namespace
}  // namespace seamtrack::runtime
