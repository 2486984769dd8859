#include <gtest/gtest.h>

#include <string>

#include "seamtrack/common/error.hpp"
#include "seamtrack/runtime/live_keys.hpp"

namespace seamtrack::runtime {
namespace {

// Settings where every live key differs from its default.
LiveSettings retuned() {
  LiveSettings s;
  s.servo.speed_mm_s = 6.5;
  s.servo.gains.kp << 0.7, 0.01, 0, 0, 0.6, 0, 0, 0.02, 0.4;
  s.servo.gains.ki = geometry::Vec3(0.03, 0.02, 0.01).asDiagonal();
  s.servo.gains.kd = geometry::Vec3(0.1, 0.2, 0.3).asDiagonal();
  s.servo.gains.integral_limit_mm = 0.25;
  s.hold_after_missing = 4;
  s.servo.capture_mm = 7;
  s.servo.path_gate_mm = 1.5;
  s.servo.path_reacquire_mm = 12;
  s.servo.path_smoothing_mm = 2;
  s.limits.max_step_mm = 1.25;
  s.limits.max_step_deg = 0.3;
  s.limits.max_step_correction_mm = 0.05;
  s.servo.max_correction_step_mm = 0.05;
  s.limits.max_speed_mm_s = 30;
  s.limits.max_correction_mm = 15;
  s.limits.max_correction_deg = 5;
  s.limits.action = control::LimitAction::hold;
  return s;
}

// What a recording stores (live_value as JSON text) set back through the config
// parser gives the same value, for every key: the replay relies on it.
TEST(LiveKeys, EveryValueRoundTripsThroughItsText) {
  const LiveSettings want = retuned();
  const LiveSettings base;
  for (std::string_view k : live_keys()) {
    const std::string key(k);
    const nlohmann::json v = live_value(want, key);
    ASSERT_NE(v, live_value(base, key)) << key << ": the test value must differ from the default";
    const LiveSettings got = with_live_value(base, key, v.dump(), "test");
    EXPECT_EQ(live_value(got, key), v) << key;
    // Only that key changed.
    for (std::string_view other : live_keys()) {
      if (other == k) continue;
      EXPECT_EQ(live_value(got, other), live_value(base, other)) << key << " changed " << other;
    }
  }
  EXPECT_EQ(live_values(want).size(), live_keys().size());
}

TEST(LiveKeys, BadKeysAndValuesAreRefusedWithTheirName) {
  const LiveSettings s;
  EXPECT_FALSE(is_live_key("capture.fps"));
  EXPECT_THROW((void)live_value(s, "control.nope"), Error);
  try {
    (void)with_live_value(s, "control.speed_mm_s", "-3", "seamctl set control.speed_mm_s");
    FAIL() << "a negative speed was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("speed_mm_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("seamctl set control.speed_mm_s"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)with_live_value(s, "capture.fps", "30", "test"), Error);
}

}  // namespace
}  // namespace seamtrack::runtime
