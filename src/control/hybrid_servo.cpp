#include "seamtrack/control/hybrid_servo.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "seamtrack/geometry/jacobian.hpp"

namespace seamtrack::control {

using geometry::Vec2;
using geometry::Vec3;

const char* to_string(StepStatus s) noexcept {
  switch (s) {
    case StepStatus::tracking: return "tracking";
    case StepStatus::coasting: return "coasting";
    case StepStatus::approaching: return "approaching";
    case StepStatus::not_taught: return "not taught";
  }
  return "unknown";
}

HybridServo::HybridServo(const geometry::SensorModel& estimated_sensor, const ServoSettings& settings)
    : sensor_(estimated_sensor) {
  set_settings(settings);
  reset();
}

void HybridServo::set_settings(const ServoSettings& s) noexcept {
  settings_ = s;
  settings_.fit_points = std::clamp(s.fit_points, 2, kMaxPoints);
  if (settings_.travel_direction.norm() > 0) settings_.travel_direction.normalize();
}

void HybridServo::teach(const Vec2& desired_pixel) noexcept {
  desired_ = desired_pixel;
  taught_ = true;
  reset();
}

void HybridServo::reset() noexcept {
  n_points_ = head_ = 0;
  path_count_ = path_head_ = 0;
  path_rejections_ = 0;
  rejecting_ = false;
  direction_ = settings_.travel_direction;
  integral_.setZero();
  last_error_.setZero();
  have_last_error_ = false;
  on_path_ = false;
}

Vec3 HybridServo::fit_direction() const noexcept {
  const int n = std::min(n_points_, settings_.fit_points);
  if (n < 2) return direction_;
  Vec3 mean = Vec3::Zero();
  for (int i = 0; i < n; ++i) mean += points_[std::size_t((head_ - 1 - i + kMaxPoints) % kMaxPoints)];
  mean /= n;
  geometry::Mat3 cov = geometry::Mat3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 d = points_[std::size_t((head_ - 1 - i + kMaxPoints) % kMaxPoints)] - mean;
    cov += d * d.transpose();
  }
  // Too little spread (robot standing still): keep the last direction.
  if (cov.trace() < 1e-6) return direction_;
  const Eigen::SelfAdjointEigenSolver<geometry::Mat3> es(cov);
  Vec3 dir = es.eigenvectors().col(2);
  // Orient with the travel direction (the history is ordered, so also check it).
  const Vec3 newest = points_[std::size_t((head_ - 1 + kMaxPoints) % kMaxPoints)];
  const Vec3 oldest = points_[std::size_t((head_ - n + kMaxPoints) % kMaxPoints)];
  const double order = dir.dot(newest - oldest);
  if (order < 0 || (order == 0 && dir.dot(direction_) < 0)) dir = -dir;
  return dir;
}

Vec3 HybridServo::pid(const Vec3& e) noexcept {
  const ServoGains& g = settings_.gains;
  const Vec3 candidate = integral_ + e;
  const Vec3 de = have_last_error_ ? Vec3(e - last_error_) : Vec3::Zero();
  last_error_ = e;
  have_last_error_ = true;
  // Conditional integration: the integral stops growing at its limit, and while
  // the output is held at max_correction_step_mm.
  const Vec3 out = g.kp * e + g.ki * candidate + g.kd * de;
  const double max = settings_.max_correction_step_mm;
  const bool saturated = out.norm() > max;
  if (!saturated && ((g.ki * candidate).cwiseAbs().array() <= g.integral_limit_mm).all()) integral_ = candidate;
  const Vec3 u = g.kp * e + g.ki * integral_ + g.kd * de;
  return u.norm() > max ? Vec3(u * (max / u.norm())) : u;
}

const Vec3& HybridServo::path_point(int i) const noexcept {
  return path_[std::size_t((path_head_ - path_count_ + i + 2 * kMaxPathPoints) % kMaxPathPoints)];
}

bool HybridServo::fit_path_at(int segment, double t, LocalPath& fit) const noexcept {
  const double h = settings_.path_smoothing_mm;
  if (h <= 0) return false;
  // Least squares in s / h (well conditioned), one 3×3 system for the three coordinates.
  geometry::Mat3 a = geometry::Mat3::Zero(), b = geometry::Mat3::Zero();
  int n = 0;
  double lo = 0, hi = 0;
  const auto add = [&](int i, double s) {
    const Vec3 q(1, s / h, (s / h) * (s / h));
    a += q * q.transpose();
    b += q * path_point(i).transpose();
    lo = std::min(lo, s), hi = std::max(hi, s);
    ++n;
  };
  const double seg_len = (path_point(segment + 1) - path_point(segment)).norm();
  double s = -t * seg_len;
  for (int i = segment; i >= 0 && s >= -h; --i) {
    add(i, s);
    if (i > 0) s -= (path_point(i) - path_point(i - 1)).norm();
  }
  s = (1 - t) * seg_len;
  for (int i = segment + 1; i < path_count_ && s <= h; ++i) {
    add(i, s);
    if (i + 1 < path_count_) s += (path_point(i + 1) - path_point(i)).norm();
  }
  // Points on both sides, over most of the window: else the fit extrapolates.
  if (n < 5 || lo > -0.5 * h || hi < 0.5 * h) return false;
  const Eigen::LDLT<geometry::Mat3> ldlt(a);
  if (ldlt.info() != Eigen::Success) return false;
  const geometry::Mat3 c = ldlt.solve(b);
  if (!c.allFinite()) return false;
  fit.c0 = c.row(0).transpose();
  fit.c1 = c.row(1).transpose() / h;
  fit.c2 = c.row(2).transpose() / (h * h);
  return fit.c1.norm() > 0.5;  // s is arc length: |p'| is about 1
}

bool HybridServo::look_ahead(const geometry::Pose& w_T_e, double step_len, Vec3& error_e, Vec3& along_e) noexcept {
  if (path_count_ < 2) return false;
  const Vec3 torch = w_T_e * settings_.torch_tcp;
  const auto at = [&](int i) -> const Vec3& { return path_point(i); };
  double best = INFINITY, best_t = 0;
  int best_i = -1;
  bool before_start = false;
  for (int i = 0; i + 1 < path_count_; ++i) {
    const Vec3 ab = at(i + 1) - at(i);
    const double len2 = ab.squaredNorm();
    if (len2 <= 0) continue;
    const double t_raw = (torch - at(i)).dot(ab) / len2;
    const double t = std::clamp(t_raw, 0.0, 1.0);
    const double d = (torch - (at(i) + t * ab)).squaredNorm();
    if (d < best) {
      best = d, best_i = i, best_t = t;
      before_start = i == 0 && t_raw < 0;
    }
  }
  // The torch has not reached the measured path yet (or is far from it: the
  // first points may run sideways while the approach corrects).
  if (before_start || best_i < 0 || best > settings_.capture_mm * settings_.capture_mm) return false;
  const Vec3& a = at(best_i);
  const Vec3& b = at(best_i + 1);
  Vec3 tangent = (b - a).normalized();
  Vec3 foot = a + best_t * (b - a);
  // Along: the chord to the path one step further on, so the path's curvature is
  // fed forward (a tangent step would leave the torch outside a curve).
  Vec3 target = foot + step_len * tangent;
  LocalPath fit{};
  const bool smoothed = step_len <= settings_.path_smoothing_mm && fit_path_at(best_i, best_t, fit);
  if (smoothed) foot = fit.c0, tangent = fit.c1.normalized(), target = fit.at(step_len);
  Vec3 err = foot - torch;
  err -= err.dot(tangent) * tangent;  // across the seam only
  Vec3 from = foot;
  double left = smoothed ? 0.0 : step_len;
  for (int i = best_i + 1; i < path_count_ && left > 0; ++i) {
    const double seg = (at(i) - from).norm();
    if (seg >= left) {
      target = from + (at(i) - from) * (left / seg);
      left = 0;
    } else {
      left -= seg;
      from = at(i);
      target = from + left * tangent;  // past the newest point: straight on
    }
  }
  Vec3 along = target - foot;
  if (along.norm() > 0) along *= step_len / along.norm();
  const geometry::Mat3 r_t = w_T_e.linear().transpose();
  error_e = r_t * err;
  along_e = r_t * along;
  return true;
}

bool HybridServo::accept_path_point(const Vec3& pw) noexcept {
  const auto at = [&](int back) -> const Vec3& { return path_point(path_count_ - 1 - back); };
  const Vec3& newest = at(0);
  int back = 1;
  while (back + 1 < path_count_ && (newest - at(back)).norm() < 5.0) ++back;
  if (path_count_ < 2 || (newest - at(back)).norm() < 1.0) return true;  // no direction yet
  const Vec3 dir = (newest - at(back)).normalized();
  const Vec3 d = pw - newest;
  const double off = (d - d.dot(dir) * dir).norm();
  if (off <= settings_.path_gate_mm) {
    rejecting_ = false;
    return true;
  }
  ++path_rejections_;
  if (!rejecting_) rejecting_ = true, first_rejected_ = pw;
  if ((pw - first_rejected_).norm() < settings_.path_reacquire_mm) return false;
  // The seam really is over there: restart the path from this point.
  rejecting_ = false;
  path_count_ = 0;
  return true;
}

StepResult HybridServo::step(const Feature& f, const geometry::Pose& executed, const geometry::Pose& w_T_e) noexcept {
  StepResult r;
  // Carry the history into the current end-effector frame.
  const geometry::Pose inv = executed.inverse();
  for (int i = 0; i < std::min(n_points_, kMaxPoints); ++i) {
    Vec3& p = points_[std::size_t((head_ - 1 - i + kMaxPoints) % kMaxPoints)];
    p = inv * p;
  }
  direction_ = inv.linear() * direction_;
  if (f.valid && f.point_ee.allFinite()) {
    points_[std::size_t(head_)] = f.point_ee;
    head_ = (head_ + 1) % kMaxPoints;
    n_points_ = std::min(n_points_ + 1, kMaxPoints);
    if (settings_.mode == ServoMode::look_ahead) {
      const Vec3 pw = w_T_e * f.point_ee;
      const Vec3& last = path_[std::size_t((path_head_ - 1 + kMaxPathPoints) % kMaxPathPoints)];
      if (path_count_ == 0 || ((pw - last).norm() > 0.1 && accept_path_point(pw))) {
        path_[std::size_t(path_head_)] = pw;
        path_head_ = (path_head_ + 1) % kMaxPathPoints;
        path_count_ = std::min(path_count_ + 1, kMaxPathPoints);
      }
    }
  }
  direction_ = fit_direction();
  r.direction = direction_;
  if (!taught_) return r;

  const double step_len = settings_.speed_mm_s * settings_.period_s;
  r.along = step_len * direction_;

  Vec3 error_e, along_e;
  if (settings_.mode == ServoMode::look_ahead && look_ahead(w_T_e, step_len, error_e, along_e)) {
    // The error changes meaning (stripe point -> torch): start the PID afresh.
    if (!on_path_) integral_.setZero(), have_last_error_ = false, on_path_ = true;
    r.error_mm = error_e;
    r.correction = pid(error_e);  // move the torch toward the measured path
    r.along = along_e;
    r.status = StepStatus::tracking;
  } else if (f.valid) {
    const auto ideal_f = sensor_.camera().undistort_pixel(f.pixel);
    const auto ideal_d = sensor_.camera().undistort_pixel(desired_);
    if (ideal_f && ideal_d) {
      r.error_px = *ideal_d - *ideal_f;
      r.error_mm = geometry::image_to_end_effector_jacobian(sensor_, *ideal_f) * r.error_px;
      // The PID works on the move needed (a world-fixed point moves by -Δ in E),
      // the same sign as the look-ahead error, so its state means the same in both.
      r.correction = pid(-r.error_mm);
      r.status = settings_.mode == ServoMode::look_ahead ? StepStatus::approaching : StepStatus::tracking;
    } else {
      r.status = StepStatus::coasting;
    }
  } else {
    r.status = StepStatus::coasting;
  }
  r.move.translation = r.correction + r.along;
  return r;
}

}  // namespace seamtrack::control
