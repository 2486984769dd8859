#include "seamtrack/runtime/tracker_state.hpp"

namespace seamtrack::runtime {

const char* to_string(TrackerState s) noexcept {
  switch (s) {
    case TrackerState::idle: return "idle";
    case TrackerState::teach: return "teach";
    case TrackerState::tracking: return "tracking";
    case TrackerState::hold: return "hold";
    case TrackerState::fault: return "fault";
  }
  return "unknown";
}

const char* to_string(StateReason r) noexcept {
  switch (r) {
    case StateReason::none: return "none";
    case StateReason::started: return "started";
    case StateReason::operator_request: return "operator request";
    case StateReason::taught: return "desired image point taught";
    case StateReason::teach_failed: return "teach failed: no stable feature";
    case StateReason::not_taught: return "not taught: teach first";
    case StateReason::feature_lost: return "feature lost";
    case StateReason::camera_stalled: return "camera stalled";
    case StateReason::camera_lost: return "camera lost";
    case StateReason::link_down: return "robot link down";
    case StateReason::limit: return "safety limit";
    case StateReason::robot_alarm: return "robot alarm";
    case StateReason::weld_end: return "end of weld";
    case StateReason::shutdown: return "shutdown";
  }
  return "unknown";
}

}  // namespace seamtrack::runtime
