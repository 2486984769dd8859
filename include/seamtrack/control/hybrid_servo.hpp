// The hybrid visual servo of §6.2, one step per frame:
//  - along the seam, position-based: the last n+1 seam points, carried into the
//    current end-effector frame through the executed moves, give the seam
//    direction by a line fit; Δl = K · direction with K = speed · period;
//  - across it, image-based: the error [du, dv] between the desired image point
//    (recorded at teach) and the feature, mapped by J-hat(u, v) of (38) into an
//    end-effector-frame error, then a PID per axis with anti-windup → Δs.
// Δ = Δs + Δl is the relative move of the end-effector.
//
// Sign: Δ is the motion of the end-effector in its own frame, so a world-fixed
// point moves by -Δ in end-effector coordinates; the image loop therefore
// commands Δs = -PID(J-hat e), which makes the loop gain of (49) +Kp.
//
// Look-ahead mode (beyond the chapter): the stripe runs ahead of the torch, so
// measured seam points are kept in the world frame and the torch is steered onto
// the measured path when it gets there; the along-seam step follows the chord of
// the measured path (curvature feed-forward).
// It needs the robot's pose w_T_e each step. Until the torch reaches the first
// measured point (within capture_mm) it uses the image-space law. Measured points
// that jump away from the path in the world are refused (path_gate_mm).
#pragma once

#include <array>
#include <cstdint>

#include "seamtrack/control/move.hpp"
#include "seamtrack/geometry/sensor_model.hpp"

namespace seamtrack::control {

enum class ServoMode : std::uint8_t { image_space, look_ahead };

struct ServoGains {
  geometry::Mat3 kp = 0.5 * geometry::Mat3::Identity();
  geometry::Mat3 ki = geometry::Vec3(0.05, 0.01, 0.02).asDiagonal();
  geometry::Mat3 kd = geometry::Mat3::Zero();
  double integral_limit_mm = 0.5;  // anti-windup: |Ki ∫e| per axis, mm per step
};

struct ServoSettings {
  ServoMode mode = ServoMode::image_space;
  ServoGains gains;
  double speed_mm_s = 3.0;
  double period_s = 0.04;  // one frame
  int fit_points = 8;      // n + 1 points for the seam direction (2 .. kMaxPoints)
  // Initial guess of the seam direction in the end-effector frame (travel
  // direction), used before enough points exist and to orient the fit.
  geometry::Vec3 travel_direction = geometry::Vec3::UnitY();
  geometry::Vec3 torch_tcp = geometry::Vec3::Zero();  // torch tip in the end-effector frame
  // Look-ahead: the torch is on the measured path once it is past the first
  // measured point and at most this far from the path.
  double capture_mm = 5.0;
  // Look-ahead: a measured point further than this from the path so far (its line
  // through the last ~5 mm) is not added: the seam does not jump in the world,
  // a feature on scrap or spatter does. After the rejected points have spanned
  // path_reacquire_mm along the seam, the path restarts from them.
  double path_gate_mm = 1.0;
  double path_reacquire_mm = 15.0;
  // Look-ahead: the torch is steered onto a local quadratic fit of the measured
  // points within this distance along the path on either side of it, not onto the
  // two nearest points: each point carries a frame's noise, the seam is smooth.
  // 0: the nearest segment as measured.
  double path_smoothing_mm = 3.0;
  // Largest cross-seam correction per step the servo asks for; while its output is
  // at this limit the integrator stands still (anti-windup against the limit).
  // The control section sets it from limits.max_step_correction_mm.
  double max_correction_step_mm = 0.1;
};

struct Feature {
  bool valid = false;
  geometry::Vec2 pixel = geometry::Vec2::Zero();     // seam point, distorted pixel as measured
  geometry::Vec3 point_ee = geometry::Vec3::Zero();  // triangulated, end-effector frame
};

enum class StepStatus : std::uint8_t {
  tracking,     // feature used
  coasting,     // no feature this frame: along-seam motion only
  approaching,  // look-ahead: torch not yet at the first measured point
  not_taught,   // no desired image point: nothing commanded
};

const char* to_string(StepStatus s) noexcept;

struct StepResult {
  Move move;                                           // Δ, before the safety gate
  geometry::Vec3 correction = geometry::Vec3::Zero();  // Δs, the cross-seam part
  geometry::Vec3 along = geometry::Vec3::Zero();       // Δl
  geometry::Vec2 error_px = geometry::Vec2::Zero();    // desired - measured
  geometry::Vec3 error_mm = geometry::Vec3::Zero();    // J-hat e, or the torch-to-path error
  geometry::Vec3 direction = geometry::Vec3::Zero();   // fitted seam direction (E frame)
  StepStatus status = StepStatus::not_taught;
};

class HybridServo {
public:
  static constexpr int kMaxPoints = 64;       // direction fit history
  static constexpr int kMaxPathPoints = 512;  // look-ahead path buffer

  HybridServo(const geometry::SensorModel& estimated_sensor, const ServoSettings& settings);

  // Arc off, torch placed by the operator: the current feature becomes the
  // desired image point (§6.3).
  void teach(const geometry::Vec2& desired_pixel) noexcept;
  bool taught() const noexcept { return taught_; }
  const geometry::Vec2& desired_pixel() const noexcept { return desired_; }

  // Gains and speed may change at a frame boundary (live config).
  void set_settings(const ServoSettings& s) noexcept;
  const ServoSettings& settings() const noexcept { return settings_; }
  void reset() noexcept;  // clears history and integrators, keeps the taught point
  // Look-ahead: measured points the path gate has refused so far.
  int path_rejections() const noexcept { return path_rejections_; }

  // One frame. executed: eOld_T_eNew, the end-effector motion since the last
  // step (from the robot's position, or the acknowledged moves). w_T_e: the
  // current pose (look-ahead mode only; ignored otherwise).
  StepResult step(const Feature& feature, const geometry::Pose& executed,
                  const geometry::Pose& w_T_e = geometry::Pose::Identity()) noexcept;

private:
  geometry::Vec3 fit_direction() const noexcept;
  geometry::Vec3 pid(const geometry::Vec3& error) noexcept;
  bool look_ahead(const geometry::Pose& w_T_e, double step_len, geometry::Vec3& error_e,
                  geometry::Vec3& along_e) noexcept;

  geometry::SensorModel sensor_;
  ServoSettings settings_;
  geometry::Vec2 desired_ = geometry::Vec2::Zero();
  bool taught_ = false;

  std::array<geometry::Vec3, kMaxPoints> points_{};  // seam points, current E frame
  int n_points_ = 0;
  int head_ = 0;
  geometry::Vec3 direction_ = geometry::Vec3::UnitY();

  std::array<geometry::Vec3, kMaxPathPoints> path_{};  // look-ahead: seam points, world frame
  int path_count_ = 0;
  int path_head_ = 0;
  int path_rejections_ = 0;
  bool rejecting_ = false;
  geometry::Vec3 first_rejected_ = geometry::Vec3::Zero();
  bool accept_path_point(const geometry::Vec3& pw) noexcept;
  // The path near point t of segment i as p(s) = c0 + c1 s + c2 s² in arc length s
  // from there; false where the points do not surround it (the path's ends).
  struct LocalPath {
    geometry::Vec3 c0, c1, c2;
    geometry::Vec3 at(double s) const noexcept { return c0 + s * (c1 + s * c2); }
  };
  bool fit_path_at(int segment, double t, LocalPath& fit) const noexcept;
  const geometry::Vec3& path_point(int i) const noexcept;  // i-th oldest

  geometry::Vec3 integral_ = geometry::Vec3::Zero();
  geometry::Vec3 last_error_ = geometry::Vec3::Zero();
  bool have_last_error_ = false;
  bool on_path_ = false;  // look-ahead: the torch has reached the measured path
};

}  // namespace seamtrack::control
