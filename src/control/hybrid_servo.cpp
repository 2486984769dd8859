#include "seamtrack/control/hybrid_servo.hpp"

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
  direction_ = settings_.travel_direction;
  integral_.setZero();
  last_error_.setZero();
  have_last_error_ = false;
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
  // Conditional integration: stop integrating once the integral term is at its limit.
  if (((g.ki * candidate).cwiseAbs().array() <= g.integral_limit_mm).all()) integral_ = candidate;
  const Vec3 de = have_last_error_ ? Vec3(e - last_error_) : Vec3::Zero();
  last_error_ = e;
  have_last_error_ = true;
  return g.kp * e + g.ki * integral_ + g.kd * de;
}

bool HybridServo::look_ahead(const geometry::Pose& w_T_e, Vec3& error_e, Vec3& tangent_e) noexcept {
  if (path_count_ < 2) return false;
  const Vec3 torch = w_T_e * settings_.torch_tcp;
  const int oldest = (path_head_ - path_count_ + kMaxPathPoints) % kMaxPathPoints;
  double best = INFINITY;
  Vec3 best_point = Vec3::Zero(), best_tangent = Vec3::Zero();
  bool before_start = false;
  for (int i = 0; i + 1 < path_count_; ++i) {
    const Vec3& a = path_[std::size_t((oldest + i) % kMaxPathPoints)];
    const Vec3& b = path_[std::size_t((oldest + i + 1) % kMaxPathPoints)];
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    if (len2 <= 0) continue;
    const double t_raw = (torch - a).dot(ab) / len2;
    const double t = std::clamp(t_raw, 0.0, 1.0);
    const Vec3 p = a + t * ab;
    const double d = (torch - p).squaredNorm();
    if (d < best) {
      best = d;
      best_point = p;
      best_tangent = ab / std::sqrt(len2);
      before_start = i == 0 && t_raw < 0;
    }
  }
  // The torch has not reached the measured path yet.
  if (before_start || !std::isfinite(best)) return false;
  Vec3 err = best_point - torch;
  err -= err.dot(best_tangent) * best_tangent;  // across the seam only
  const geometry::Mat3 r_t = w_T_e.linear().transpose();
  error_e = r_t * err;
  tangent_e = r_t * best_tangent;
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
      if (path_count_ == 0 || (pw - last).norm() > 0.1) {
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

  Vec3 error_e, tangent_e;
  if (settings_.mode == ServoMode::look_ahead && look_ahead(w_T_e, error_e, tangent_e)) {
    r.error_mm = error_e;
    r.correction = pid(error_e);  // move the torch toward the measured path
    r.along = step_len * tangent_e;
    r.status = StepStatus::tracking;
  } else if (f.valid) {
    const auto ideal_f = sensor_.camera().undistort_pixel(f.pixel);
    const auto ideal_d = sensor_.camera().undistort_pixel(desired_);
    if (ideal_f && ideal_d) {
      r.error_px = *ideal_d - *ideal_f;
      r.error_mm = geometry::image_to_end_effector_jacobian(sensor_, *ideal_f) * r.error_px;
      r.correction = -pid(r.error_mm);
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
