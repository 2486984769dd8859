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

}  // namespace
}  // namespace seamtrack::runtime
