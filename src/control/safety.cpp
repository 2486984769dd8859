#include "seamtrack/control/safety.hpp"

#include <algorithm>
#include <cmath>

namespace seamtrack::control {

geometry::Pose Move::as_pose() const noexcept {
  geometry::Pose p = geometry::Pose::Identity();
  const double angle = rotation.norm();
  if (angle > 0) p.linear() = Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix();
  p.translation() = translation;
  return p;
}

const char* to_string(SafetyVerdict v) noexcept {
  switch (v) {
    case SafetyVerdict::ok: return "ok";
    case SafetyVerdict::clipped_step: return "step clipped to max_step";
    case SafetyVerdict::clipped_speed: return "step clipped to max_speed";
    case SafetyVerdict::clipped_correction: return "correction clipped to max_correction";
    case SafetyVerdict::clipped_step_correction: return "correction clipped to max_step_correction";
    case SafetyVerdict::hold_not_finite: return "hold: command not finite";
    case SafetyVerdict::hold_step: return "hold: step over max_step";
    case SafetyVerdict::hold_speed: return "hold: speed over max_speed";
    case SafetyVerdict::hold_correction: return "hold: correction over max_correction";
    case SafetyVerdict::hold_envelope: return "hold: torch would leave the work envelope";
    case SafetyVerdict::hold_step_correction: return "hold: correction over max_step_correction";
  }
  return "unknown";
}

SafetyVerdict SafetyGate::check(Move& m, const geometry::Vec3& correction_in, double period_s,
                                const geometry::Vec3& torch_now, const geometry::Mat3& w_R_e) noexcept {
  const auto hold = [&](SafetyVerdict v) {
    m = Move{};
    return v;
  };
  geometry::Vec3 correction = correction_in;
  if (!m.finite() || !correction.allFinite() || !(period_s > 0)) return hold(SafetyVerdict::hold_not_finite);
  const bool clip = limits_.action == LimitAction::clip;
  SafetyVerdict verdict = SafetyVerdict::ok;

  // Per step: the cross-seam part alone, so the travel along the seam is kept.
  // (A servo output clamped to exactly the limit passes despite rounding.)
  if (correction.norm() > limits_.max_step_correction_mm * (1 + 1e-9)) {
    if (!clip) return hold(SafetyVerdict::hold_step_correction);
    const geometry::Vec3 allowed = correction * (limits_.max_step_correction_mm / correction.norm());
    m.translation += allowed - correction;
    correction = allowed;
    verdict = SafetyVerdict::clipped_step_correction;
  }
  // Accumulated correction: the sent corrections may not carry the torch more
  // than max_correction from the taught path.
  const geometry::Vec3 next = correction_ + correction;
  if (next.norm() > limits_.max_correction_mm) {
    if (!clip) return hold(SafetyVerdict::hold_correction);
    // Scale the correction back so the accumulated sum lands on the limit.
    const geometry::Vec3 allowed = next.normalized() * limits_.max_correction_mm - correction_;
    m.translation += allowed - correction;
    correction = allowed;
    verdict = SafetyVerdict::clipped_correction;
  }
  const double deg = m.rotation.norm() * 180.0 / M_PI;
  if ((rotation_ + m.rotation).norm() * 180.0 / M_PI > limits_.max_correction_deg) {
    if (!clip) return hold(SafetyVerdict::hold_correction);
    m.rotation.setZero();
    verdict = SafetyVerdict::clipped_correction;
  } else if (deg > limits_.max_step_deg) {
    if (!clip) return hold(SafetyVerdict::hold_step);
    m.rotation *= limits_.max_step_deg / deg;
    verdict = SafetyVerdict::clipped_step;
  }

  const double step = m.translation.norm();
  const double step_limit = std::min(limits_.max_step_mm, limits_.max_speed_mm_s * period_s);
  if (step > step_limit) {
    const bool speed = limits_.max_speed_mm_s * period_s < limits_.max_step_mm;
    if (!clip) return hold(speed ? SafetyVerdict::hold_speed : SafetyVerdict::hold_step);
    const double s = step_limit / step;
    m.translation *= s;
    correction *= s;
    verdict = speed ? SafetyVerdict::clipped_speed : SafetyVerdict::clipped_step;
  }

  if (limits_.envelope_enabled) {
    const geometry::Vec3 torch_after = torch_now + w_R_e * m.translation;
    const bool inside = (torch_after.array() >= limits_.envelope_min.array()).all() &&
                        (torch_after.array() <= limits_.envelope_max.array()).all();
    if (!inside) return hold(SafetyVerdict::hold_envelope);
  }
  if (!m.finite()) return hold(SafetyVerdict::hold_not_finite);
  correction_ += correction;
  rotation_ += m.rotation;
  return verdict;
}

}  // namespace seamtrack::control
