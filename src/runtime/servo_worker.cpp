#include "seamtrack/runtime/servo_worker.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>

#include "seamtrack/common/clock.hpp"

namespace seamtrack::runtime {

ServoWorker::ServoWorker(const config::Config& config, ServoChannels channels, log::RtLogger& log,
                         std::size_t record_capacity, FrameTap* frame_tap)
    : config_(config),
      ch_(channels),
      log_(log),
      frame_tap_(frame_tap),
      pipeline_(config.vision, config.sensor),
      result_(pipeline_.make_result()),
      step_(config) {
  if (record_capacity > 0) records_ = std::make_unique<SpscQueue<FrameRecord>>(record_capacity);
}

bool ServoWorker::taught(geometry::Vec2& desired) const noexcept {
  if (!taught_.load(std::memory_order_acquire)) return false;
  desired = {desired_u_.load(std::memory_order_relaxed), desired_v_.load(std::memory_order_relaxed)};
  return true;
}

void ServoWorker::report(DaemonStats& out, double period_s) const noexcept {
  out.frames = frames_.load(std::memory_order_relaxed);
  out.features = {features_found_.load(std::memory_order_relaxed), features_missing_.load(std::memory_order_relaxed)};
  out.commands = commands_.load(std::memory_order_relaxed);
  out.holds = holds_.load(std::memory_order_relaxed);
  out.limit_events = limit_events_.load(std::memory_order_relaxed);
  out.tracking_error = {last_error_px_.load(std::memory_order_relaxed), last_error_mm_.load(std::memory_order_relaxed)};
  out.latency.vision = latency_stats(vision_hist_);
  out.latency.control = latency_stats(control_hist_);
  out.latency.frame_to_command = latency_stats(frame_to_command_hist_);
  out.latency.servo_period = latency_stats(servo_period_hist_);
  // Servo period jitter: how far the period strays from its median (a frame
  // period when the servo keeps up).
  const auto s = servo_period_hist_.summary();
  const double fps = 1.0 / period_s;
  out.servo_jitter = {fps > 0 ? 1e6 / fps : 0.0, (s.p99_ns - s.p50_ns) / 1e3,
                      (servo_period_hist_.quantile(0.999) - s.p50_ns) / 1e3, (s.max_ns - s.p50_ns) / 1e3};
}

void ServoWorker::send(RobotCommand c) noexcept {
  c.seq = ++command_seq_;
  ch_.commands.write(c);
}

void ServoWorker::send_hold(std::int64_t now_ns) noexcept {
  RobotCommand c;
  c.hold = true;
  c.frame_ts_ns = now_ns;
  send(c);
}

void ServoWorker::transition(TrackerState s, StateReason r, std::int64_t now_ns) noexcept {
  const StateSnapshot cur = ch_.state.get();
  if (cur.state == s && cur.reason == r) return;
  ch_.state.set(s, r, now_ns);
  log_.info("state {} -> {}: {}", to_string(cur.state), to_string(s), to_string(r));
  if (s == TrackerState::hold || s == TrackerState::fault) {
    holds_.fetch_add(1, std::memory_order_relaxed);
    send_hold(now_ns);
  }
}

void ServoWorker::watch(std::int64_t now) noexcept {
  const TrackerState st = ch_.state.get().state;
  const bool active = st == TrackerState::tracking || st == TrackerState::teach;
  if (active && robot_.link == robot::LinkState::down && st == TrackerState::tracking)
    transition(TrackerState::hold, StateReason::link_down, now);
  const std::uint64_t losses = ch_.camera.losses.load(std::memory_order_relaxed);
  const bool lost_since = losses != seen_camera_losses_;
  seen_camera_losses_ = losses;
  if (active && (lost_since || ch_.camera.lost.load(std::memory_order_relaxed)))
    transition(TrackerState::hold, StateReason::camera_lost, now);
  else if (active && ch_.camera.stalled.load(std::memory_order_relaxed))
    transition(TrackerState::hold, StateReason::camera_stalled, now);
  if (st == TrackerState::tracking && robot_.alarm) transition(TrackerState::fault, StateReason::robot_alarm, now);
}

void ServoWorker::run(const std::atomic<bool>& running) noexcept {
  const int timeout_ms = config_.capture.timeout_ms;
  while (running.load(std::memory_order_acquire)) {
    heartbeat_.beat();
    pollfd p{ch_.wake_fd, POLLIN, 0};
    const int r = poll(&p, 1, std::clamp(timeout_ms / 4, 1, Heartbeat::kSliceMs));
    const std::int64_t now = common::monotonic_ns();
    OperatorCommand op;
    while (ch_.operator_commands.try_pop(op)) apply(op, now);
    LiveSettings ls;
    if (ch_.live.read(ls)) {
      step_.set_live(ls);
      log_.info("live settings applied");
    }
    RobotSnapshot rs;
    if (ch_.robot.read(rs)) robot_ = rs;
    watch(now);
    if (r <= 0) continue;
    std::uint64_t ticks;
    if (read(ch_.wake_fd, &ticks, sizeof ticks) < 0) {}
    capture::FrameView d;
    if (!ch_.ring.pop_latest(d)) continue;
    if (last_wake_ns_ != 0) servo_period_hist_.record(now - last_wake_ns_);
    last_wake_ns_ = now;
    FrameRecord rec;
    rec.sequence = d.sequence;
    rec.frame_ns = d.timestamp_ns;
    rec.state = ch_.state.get().state;  // the state the frame is processed in
    frame(d, now, rec);
    record(d, rec);
    ch_.ring.give_back(d.index);
  }
  // Leaving: whatever the state, the arm is held.
  send_hold(common::monotonic_ns());
  ch_.state.set(TrackerState::idle, StateReason::shutdown, common::monotonic_ns());
}

void ServoWorker::apply(OperatorCommand c, std::int64_t now) noexcept {
  const TrackerState st = ch_.state.get().state;
  switch (c) {
    case OperatorCommand::teach:
      step_.begin_teach();
      pipeline_.fix_joint(vision::JointType::none);  // joint: auto classifies the teach frames
      transition(TrackerState::teach, StateReason::operator_request, now);
      break;
    case OperatorCommand::start:
    case OperatorCommand::resume: {
      // A start clears the servo's history; a resume from a hold keeps it.
      if (!step_.begin_tracking(c == OperatorCommand::start || st == TrackerState::idle)) {
        transition(st, StateReason::not_taught, now);
        break;
      }
      RobotCommand release;
      release.release = true;
      release.frame_ts_ns = now;
      send(release);
      transition(TrackerState::tracking, StateReason::operator_request, now);
      break;
    }
    case OperatorCommand::stop:
      transition(TrackerState::idle, StateReason::operator_request, now);
      send_hold(now);
      break;
    case OperatorCommand::hold: transition(TrackerState::hold, StateReason::operator_request, now); break;
  }
}

void ServoWorker::record(const capture::FrameView& d, FrameRecord& rec) noexcept {
  if (!records_) return;
  rec.done_ns = common::monotonic_ns();
  rec.have_pose = robot_.have_pose;
  rec.w_T_e = robot_.w_T_e;
  rec.pose_ns = robot_.pose_ns;
  rec.link = std::uint8_t(robot_.link);
  if (!records_->try_push(rec)) records_dropped_.fetch_add(1, std::memory_order_relaxed);
  if (frame_tap_) frame_tap_->offer(d.sequence, d.image);
}

void ServoWorker::frame(const capture::FrameView& d, std::int64_t now, FrameRecord& rec) noexcept {
  frames_.fetch_add(1, std::memory_order_relaxed);
  const std::int64_t t0 = common::monotonic_ns();
  pipeline_.process(d.image, result_);
  const std::int64_t t1 = common::monotonic_ns();
  vision_hist_.record(t1 - t0);
  FrameInput in;
  in.state = ch_.state.get().state;
  in.feature = result_.ok();
  (in.feature ? features_found_ : features_missing_).fetch_add(1, std::memory_order_relaxed);
  if (in.feature) {
    in.pixel = result_.seam.uv;
    in.joint = result_.joint;
    in.point_e = config_.sensor.hand_eye * result_.seam.xyz;
  }
  in.have_pose = robot_.have_pose;
  in.w_T_e = robot_.w_T_e;

  const FrameOutcome out = step_.decide(in);
  step_.record(in, out, rec);
  if (out.stepped) {
    last_error_px_.store(out.step.error_px.norm(), std::memory_order_relaxed);
    last_error_mm_.store(out.step.error_mm.norm(), std::memory_order_relaxed);
    if (out.verdict != control::SafetyVerdict::ok) {
      limit_events_.fetch_add(1, std::memory_order_relaxed);
      log_.warn("safety: {}", control::to_string(out.verdict));
    }
  }
  switch (out.decision) {
    case FrameDecision::none:
    case FrameDecision::teaching: return;
    case FrameDecision::teach_failed: transition(TrackerState::idle, StateReason::teach_failed, now); return;
    case FrameDecision::taught: {
      const geometry::Vec2& px = step_.servo().desired_pixel();
      desired_u_.store(px.x(), std::memory_order_relaxed);
      desired_v_.store(px.y(), std::memory_order_relaxed);
      taught_.store(true, std::memory_order_release);
      pipeline_.fix_joint(step_.taught_joint());  // joint: auto reads the pass as the family taught
      log_.info("taught desired image point ({}, {})", px.x(), px.y());
      transition(TrackerState::idle, StateReason::taught, now);
      return;
    }
    case FrameDecision::hold_feature_lost: transition(TrackerState::hold, StateReason::feature_lost, now); return;
    case FrameDecision::hold_limit: transition(TrackerState::hold, StateReason::limit, now); return;
    case FrameDecision::command: break;
  }
  RobotCommand c;
  c.move_valid = true;
  c.move = out.move;
  c.speed_mm_s = out.speed_mm_s;
  c.frame_ts_ns = d.timestamp_ns;
  send(c);
  commands_.fetch_add(1, std::memory_order_relaxed);
  const std::int64_t t2 = common::monotonic_ns();
  control_hist_.record(t2 - t1);
  frame_to_command_hist_.record(t2 - d.timestamp_ns);
}

}  // namespace seamtrack::runtime
