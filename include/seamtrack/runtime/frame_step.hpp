// The servo thread's decision on one frame, from the vision result and the
// robot state to a command or a hold: teach averaging and its spread check, the
// hold after hold_after_missing frames without a feature, the hybrid servo step
// (its look-ahead path gate included), the safety gate and the commanded speed.
// seamd's servo thread and the offline replay (--replay-recording) both run it,
// so a replayed weld decides frame for frame what the daemon decided.
// The state machine stays with the caller, which acts on the decision.
// Real-time: noexcept, no allocation, no lock after construction.
#pragma once

#include <cstdint>
#include <string_view>

#include "seamtrack/control/hybrid_servo.hpp"
#include "seamtrack/control/safety.hpp"
#include "seamtrack/runtime/tracker_state.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::config {
struct Config;
}

namespace seamtrack::runtime {

struct FrameRecord;

// Live-tunable settings, swapped in at a frame boundary.
struct LiveSettings {
  control::ServoSettings servo;
  control::SafetyLimits limits;
  int hold_after_missing = 10;
};

struct TeachSettings {
  int frames = 10;             // control.teach_frames
  double max_spread_px = 1.0;  // control.teach_max_spread_px
};

enum class FrameDecision : std::uint8_t {
  none,               // neither teaching nor tracking
  teaching,           // teach frame averaged (or no feature to average)
  taught,             // desired image point set: back to idle
  teach_failed,       // the feature wandered more than max_spread_px: back to idle
  command,            // a move for the robot
  hold_feature_lost,  // hold_after_missing frames in a row without a feature
  hold_limit,         // the safety gate turned the step into a hold
};

const char* to_string(FrameDecision d) noexcept;
bool parse_frame_decision(std::string_view s, FrameDecision& out) noexcept;

struct FrameInput {
  TrackerState state = TrackerState::idle;  // the state the frame is processed in
  bool feature = false;
  geometry::Vec2 pixel = geometry::Vec2::Zero();    // seam point (u, v)
  geometry::Vec3 point_e = geometry::Vec3::Zero();  // end-effector frame, mm
  bool have_pose = false;
  geometry::Pose w_T_e = geometry::Pose::Identity();  // the robot's last reported pose
  vision::JointType joint = vision::JointType::none;  // the family read (joint: auto's pick), none: unknown
};

struct FrameOutcome {
  FrameDecision decision = FrameDecision::none;
  bool stepped = false;  // the servo stepped (step, verdict valid)
  control::StepResult step;
  control::SafetyVerdict verdict = control::SafetyVerdict::ok;
  control::Move move;     // as sent, after the gate (decision command)
  double speed_mm_s = 0;  // (decision command)
};

// How often the operator's teach / start-or-resume / start-with-reset and live
// settings reached the step: recorded with every frame, so a replay applies them
// where the daemon did (a resume keeps the servo's history, a start clears it).
struct StepEvents {
  std::uint32_t teach = 0, track = 0, reset = 0;
  std::uint32_t live = 0;  // live settings swapped in (start-up, seamctl set, reload)
};

class FrameStep {
public:
  // The config's sensor model, control section and frame period (capture.fps).
  explicit FrameStep(const config::Config& config);
  // device_fps: the rate the started source reports (0: unknown). The servo's
  // period is one frame: the device's rate, else capture.fps, else 25 Hz; the
  // along-seam feed per frame and the gate's speed limit scale with it.
  static LiveSettings live_settings(const config::Config& config, double device_fps = 0);
  static double frame_period_s(double config_fps, double device_fps) noexcept;

  void set_live(const LiveSettings& live) noexcept;
  const LiveSettings& live() const noexcept { return live_; }

  void begin_teach() noexcept;
  // The family the teach frames named (none when unknown): with joint: auto the pass
  // is read with it (vision::Pipeline::fix_joint).
  vision::JointType taught_joint() const noexcept { return teach_joint_; }
  // Start (reset: clear the servo's history and the gate's accumulators) or
  // resume. False, and nothing changes, when no image point is taught.
  bool begin_tracking(bool reset) noexcept;
  FrameOutcome decide(const FrameInput& in) noexcept;

  const control::HybridServo& servo() const noexcept { return servo_; }
  const StepEvents& events() const noexcept { return events_; }
  // The frame's feature and decision into its record (decision, step, verdict,
  // command, events); and a recorded frame back as the step's input.
  void record(const FrameInput& in, const FrameOutcome& o, FrameRecord& rec) const noexcept;
  static FrameInput input_of(const FrameRecord& rec) noexcept;

private:
  control::HybridServo servo_;
  control::SafetyGate gate_;
  LiveSettings live_;
  TeachSettings teach_;
  StepEvents events_;
  int missing_ = 0;
  int teach_count_ = 0;
  vision::JointType teach_joint_ = vision::JointType::none;
  geometry::Vec2 teach_sum_ = geometry::Vec2::Zero(), teach_min_ = geometry::Vec2::Zero(),
                 teach_max_ = geometry::Vec2::Zero();
  geometry::Pose last_pose_ = geometry::Pose::Identity();
  bool have_last_pose_ = false;
};

}  // namespace seamtrack::runtime
