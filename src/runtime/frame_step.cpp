#include "seamtrack/runtime/frame_step.hpp"

#include <algorithm>
#include <iterator>

#include "seamtrack/config/config.hpp"
#include "seamtrack/runtime/frame_record.hpp"

namespace seamtrack::runtime {

namespace {
// Indexed by FrameDecision: the names records.jsonl carries.
constexpr std::string_view kDecisionNames[] = {"none",    "teaching",          "taught",    "teach_failed",
                                               "command", "hold_feature_lost", "hold_limit"};
}  // namespace

const char* to_string(FrameDecision d) noexcept {
  const auto i = std::size_t(d);
  return i < std::size(kDecisionNames) ? kDecisionNames[i].data() : "unknown";
}

bool parse_frame_decision(std::string_view s, FrameDecision& out) noexcept {
  for (std::size_t i = 0; i < std::size(kDecisionNames); ++i)
    if (s == kDecisionNames[i]) {
      out = FrameDecision(i);
      return true;
    }
  return false;
}

double FrameStep::frame_period_s(double config_fps, double device_fps) noexcept {
  if (device_fps > 0) return 1.0 / device_fps;
  return 1.0 / (config_fps > 0 ? config_fps : 25.0);
}

LiveSettings FrameStep::live_settings(const config::Config& config, double device_fps) {
  LiveSettings live;
  live.servo = config.control.servo;
  live.servo.period_s = frame_period_s(config.capture.fps, device_fps);
  live.limits = config.control.limits;
  live.hold_after_missing = config.control.hold_after_missing;
  return live;
}

FrameStep::FrameStep(const config::Config& config)
    : servo_(config.sensor.model(), live_settings(config).servo),
      gate_(config.control.limits),
      live_(live_settings(config)),
      teach_{config.control.teach_frames, config.control.teach_max_spread_px} {}

void FrameStep::set_live(const LiveSettings& live) noexcept {
  ++events_.live;
  live_ = live;
  servo_.set_settings(live_.servo);
  gate_.set_limits(live_.limits);
}

void FrameStep::begin_teach() noexcept {
  ++events_.teach;
  teach_count_ = 0;
  teach_joint_ = vision::JointType::none;
  teach_sum_.setZero();
}

bool FrameStep::begin_tracking(bool reset) noexcept {
  if (!servo_.taught()) return false;
  ++events_.track;
  if (reset) {
    ++events_.reset;
    servo_.reset();
    gate_.reset();
  }
  missing_ = 0;
  have_last_pose_ = false;
  return true;
}

FrameOutcome FrameStep::decide(const FrameInput& in) noexcept {
  FrameOutcome out;
  if (in.state == TrackerState::teach) {
    out.decision = FrameDecision::teaching;
    if (!in.feature) return out;
    const geometry::Vec2& uv = in.pixel;
    // Every teach frame names one family (joint: auto): a start read as two is no stable feature.
    if (in.joint != vision::JointType::none) {
      if (teach_joint_ != vision::JointType::none && in.joint != teach_joint_) {
        out.decision = FrameDecision::teach_failed;
        return out;
      }
      teach_joint_ = in.joint;
    }
    if (teach_count_ == 0) teach_min_ = teach_max_ = uv;
    teach_min_ = teach_min_.cwiseMin(uv);
    teach_max_ = teach_max_.cwiseMax(uv);
    teach_sum_ += uv;
    ++teach_count_;
    if ((teach_max_ - teach_min_).maxCoeff() > teach_.max_spread_px) {
      out.decision = FrameDecision::teach_failed;
    } else if (teach_count_ >= teach_.frames) {
      servo_.teach(teach_sum_ / teach_count_);
      out.decision = FrameDecision::taught;
    }
    return out;
  }
  if (in.state != TrackerState::tracking) return out;

  // Executed motion since the last frame, from the robot's reported pose.
  geometry::Pose executed = geometry::Pose::Identity();
  if (in.have_pose) {
    if (have_last_pose_) executed = last_pose_.inverse() * in.w_T_e;
    last_pose_ = in.w_T_e;
    have_last_pose_ = true;
  }
  control::Feature f;
  if (in.feature) {
    f.valid = true;
    f.pixel = in.pixel;
    f.point_ee = in.point_e;
    missing_ = 0;
  } else if (++missing_ >= live_.hold_after_missing) {
    out.decision = FrameDecision::hold_feature_lost;
    return out;
  }
  out.step = servo_.step(f, executed, in.w_T_e);
  out.stepped = true;
  out.move = out.step.move;
  const geometry::Vec3 torch = in.w_T_e * live_.servo.torch_tcp;
  out.verdict = gate_.check(out.move, out.step.correction, live_.servo.period_s, torch, in.w_T_e.linear());
  if (control::is_hold(out.verdict)) {
    out.decision = FrameDecision::hold_limit;
    return out;
  }
  out.decision = FrameDecision::command;
  // Finish the step well within one frame period (the controller refuses a move
  // while one runs), never slower than the weld speed.
  out.speed_mm_s = std::max(live_.servo.speed_mm_s, 1.5 * out.move.translation.norm() / live_.servo.period_s);
  return out;
}

void FrameStep::record(const FrameInput& in, const FrameOutcome& o, FrameRecord& rec) const noexcept {
  rec.feature = in.feature;
  rec.pixel = in.pixel;
  rec.point_e = in.point_e;
  rec.decision = o.decision;
  rec.events = events_;
  rec.live = live_;
  rec.stepped = o.stepped;
  rec.step_status = o.stepped ? std::uint8_t(o.step.status) : 0;
  rec.verdict = o.stepped ? std::uint8_t(o.verdict) : 0;
  rec.error_px = o.stepped ? o.step.error_px : geometry::Vec2::Zero();
  rec.error_mm = o.stepped ? o.step.error_mm : geometry::Vec3::Zero();
  rec.commanded = o.decision == FrameDecision::command;
  rec.move = rec.commanded ? o.move : control::Move{};
  rec.speed_mm_s = rec.commanded ? o.speed_mm_s : 0;
}

FrameInput FrameStep::input_of(const FrameRecord& rec) noexcept {
  return {rec.state, rec.feature, rec.pixel, rec.point_e, rec.have_pose, rec.w_T_e};
}

}  // namespace seamtrack::runtime
