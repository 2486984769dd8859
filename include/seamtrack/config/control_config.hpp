// The `control:` section: the hybrid servo's mode, gains and speed, the safety
// limits, and when to hold. Keys marked live in docs/config.md may change while
// tracking (seamctl set, SIGHUP); they are applied at a frame boundary.
#pragma once

#include "seamtrack/config/node.hpp"
#include "seamtrack/control/hybrid_servo.hpp"
#include "seamtrack/control/safety.hpp"

namespace seamtrack::config {

struct ControlConfig {
  control::ServoSettings servo{};   // period_s is set from the camera rate at start-up
  control::SafetyLimits limits{};
  int hold_after_missing = 10;      // frames without a feature before a hold
  int teach_frames = 10;            // frames averaged for the desired image point
  double teach_max_spread_px = 1.0; // refuse to teach on a feature that wanders more
};

ControlConfig parse_control(const Node& node);

// A gain: a number (times I), three numbers (diagonal) or a 3x3 matrix.
geometry::Mat3 parse_gain(const Node& node);

}  // namespace seamtrack::config
