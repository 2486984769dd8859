// The hybrid servo in a geometric closed loop: a seam curve on the plane z = 0,
// the chapter's sensor looking down at it, the robot executing each relative
// move exactly. The feature is where the laser plane crosses the seam, imaged
// through the true sensor and triangulated back, as the vision stage would.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>
#include <random>

#include "seamtrack/control/hybrid_servo.hpp"
#include "seamtrack/control/safety.hpp"
#include "seamtrack/geometry/sensor_settings.hpp"

using namespace seamtrack;
using namespace seamtrack::control;
using geometry::Pose;
using geometry::Vec2;
using geometry::Vec3;

namespace {

struct Cell {
  geometry::SensorModel sensor = geometry::chapter_sensor().model();
  std::function<Vec3(double)> seam;  // arc-length parameter -> world point on z = 0
  Pose w_T_e = Pose::Identity();
  double s_hint = 0;
  Vec3 k = Vec3::Zero();  // seam direction at s = 0

  Cell() {
    // Camera straight down, 223.7 mm above the plane (where the optical axis meets the laser plane).
    const geometry::Mat3 w_R_c = Vec3(1, -1, -1).asDiagonal();
    const Vec3 w_t_c(0, 0, -1.0 / sensor.plane().c);
    w_T_e.linear() = w_R_c * sensor.e_T_c().linear().transpose();
    w_T_e.translation() = w_t_c - w_T_e.linear() * sensor.e_T_c().translation();
    const Vec3 n_w = w_R_c * sensor.plane().normal();
    const Vec3 stripe = n_w.cross(Vec3::UnitZ()).normalized();
    k = Vec3::UnitZ().cross(stripe).normalized();
  }

  Pose c_T_w() const { return (w_T_e * sensor.e_T_c()).inverse(); }

  // Where the laser plane crosses the seam: root of the plane residual along the seam.
  std::optional<Feature> observe() {
    const Pose cw = c_T_w();
    const auto f = [&](double s) { return sensor.plane().residual(cw * seam(s)); };
    for (double lo = s_hint - 60; lo < s_hint + 60; lo += 0.5) {
      double a = lo, b = lo + 0.5;
      if ((f(a) > 0) == (f(b) > 0)) continue;
      for (int i = 0; i < 80; ++i) {
        const double m = 0.5 * (a + b);
        ((f(a) > 0) == (f(m) > 0) ? a : b) = m;
      }
      s_hint = 0.5 * (a + b);
      const auto px = sensor.camera_to_pixel(cw * seam(s_hint));
      if (!px || px->x() < 0 || px->y() < 0 || px->x() > 767 || px->y() > 575) return std::nullopt;
      const geometry::RayHit hit = sensor.pixel_to_end_effector(*px);
      if (!hit) return std::nullopt;
      return Feature{true, *px, hit.point};
    }
    return std::nullopt;
  }

  // Lateral distance (in the plane) of a world point from the seam.
  double distance_to_seam(const Vec3& p) const {
    // Coarse scan, then a fine one around the best sample.
    double best = 1e9, at = 0;
    for (double s = -100; s < 1000; s += 1.0) {
      const double d = (Vec3(seam(s) - p)).head<2>().norm();
      if (d < best) best = d, at = s;
    }
    for (double s = at - 1; s < at + 1; s += 0.001) best = std::min(best, (Vec3(seam(s) - p)).head<2>().norm());
    return best;
  }
};

ServoSettings settings_for(const Cell& c, ServoMode mode, double speed) {
  ServoSettings s;
  s.mode = mode;
  s.speed_mm_s = speed;
  s.period_s = 0.04;
  s.travel_direction = c.w_T_e.linear().transpose() * c.k;
  return s;
}

}  // namespace

TEST(HybridServo, StraightSeamWithOffsetTaughtPathConverges) {
  Cell cell;
  const Vec3 k = cell.k, lateral = Vec3::UnitZ().cross(cell.k);
  cell.seam = [k](double s) { return Vec3(s * k); };
  const auto taught = cell.observe();
  ASSERT_TRUE(taught);
  HybridServo servo(cell.sensor, settings_for(cell, ServoMode::image_space, 3.0));
  servo.teach(taught->pixel);

  // The robot starts 3 mm off the seam and turned by 2 degrees.
  cell.w_T_e.pretranslate(3.0 * lateral);
  cell.w_T_e.linear() = Eigen::AngleAxisd(2 * M_PI / 180, Vec3::UnitZ()).toRotationMatrix() * cell.w_T_e.linear();
  Pose executed = Pose::Identity();
  double last_err = 1e9, travelled = 0;
  for (int i = 0; i < 400; ++i) {
    const auto f = cell.observe();
    ASSERT_TRUE(f) << "lost the seam at step " << i;
    const StepResult r = servo.step(*f, executed);
    ASSERT_EQ(r.status, StepStatus::tracking);
    ASSERT_TRUE(r.move.finite());
    executed = r.move.as_pose();
    cell.w_T_e = cell.w_T_e * executed;
    travelled += r.along.norm();
    if (i == 0) {
      EXPECT_GT(r.error_px.norm(), 5.0);  // really off at the start
    }
    last_err = r.error_px.norm();
  }
  EXPECT_LT(last_err, 0.05);                 // the feature sits on the taught image point
  EXPECT_NEAR(travelled, 400 * 0.12, 1e-6);  // 3 mm/s for 16 s
  // The stripe point is on the seam: feature's world position lies on the seam line.
  const auto f = cell.observe();
  const Vec3 pw = cell.w_T_e * f->point_ee;
  EXPECT_LT(cell.distance_to_seam(pw), 0.01);
}

TEST(HybridServo, NoFeatureCoastsAlongTheLastDirection) {
  Cell cell;
  const Vec3 k = cell.k;
  cell.seam = [k](double s) { return Vec3(s * k); };
  HybridServo servo(cell.sensor, settings_for(cell, ServoMode::image_space, 5.0));
  servo.teach(cell.observe()->pixel);
  Pose executed = Pose::Identity();
  for (int i = 0; i < 20; ++i) {
    const StepResult r = servo.step(*cell.observe(), executed);
    executed = r.move.as_pose();
    cell.w_T_e = cell.w_T_e * executed;
  }
  const StepResult coast = servo.step(Feature{}, executed);
  EXPECT_EQ(coast.status, StepStatus::coasting);
  EXPECT_EQ(coast.correction, Vec3::Zero());
  EXPECT_NEAR((cell.w_T_e.linear() * coast.along).normalized().dot(k), 1.0, 1e-6);
}

TEST(HybridServo, NothingCommandedBeforeTeach) {
  Cell cell;
  const Vec3 k = cell.k;
  cell.seam = [k](double s) { return Vec3(s * k); };
  HybridServo servo(cell.sensor, settings_for(cell, ServoMode::image_space, 3.0));
  const StepResult r = servo.step(*cell.observe(), Pose::Identity());
  EXPECT_EQ(r.status, StepStatus::not_taught);
  EXPECT_EQ(r.move.translation, Vec3::Zero());
}

// On a curved seam the stripe runs ahead of the torch: steering the stripe point
// (the chapter's image-space law) leaves the torch off the seam by about the
// chord error; steering the torch along the measured path does not.
TEST(HybridServo, LookAheadKeepsTheTorchOnACurvedSeam) {
  double torch_error[2] = {0, 0};
  for (int m = 0; m < 2; ++m) {
    Cell cell;
    const Vec3 k = cell.k, lateral = Vec3::UnitZ().cross(cell.k);
    const double radius = 150;
    // Straight for 40 mm, then an arc of radius 150 mm turning towards `lateral`.
    cell.seam = [=](double s) {
      if (s < 40) return Vec3(s * k);
      const double phi = (s - 40) / radius;
      return Vec3(40 * k + radius * std::sin(phi) * k + radius * (1 - std::cos(phi)) * lateral);
    };
    const auto taught = cell.observe();
    ASSERT_TRUE(taught);
    ServoSettings st = settings_for(cell, m == 0 ? ServoMode::image_space : ServoMode::look_ahead, 10.0);
    // Torch tip on the seam 25 mm behind the stripe.
    st.torch_tcp = cell.w_T_e.inverse() * Vec3(cell.w_T_e * taught->point_ee - 25 * k);
    HybridServo servo(cell.sensor, st);
    servo.teach(taught->pixel);
    Pose executed = Pose::Identity();
    double worst = 0;
    for (int i = 0; i < 500; ++i) {  // 200 mm at 10 mm/s
      const auto f = cell.observe();
      const StepResult r = servo.step(f.value_or(Feature{}), executed, cell.w_T_e);
      executed = r.move.as_pose();
      cell.w_T_e = cell.w_T_e * executed;
      if (i > 150) worst = std::max(worst, cell.distance_to_seam(cell.w_T_e * st.torch_tcp));
    }
    torch_error[m] = worst;
  }
  RecordProperty("torch_error_image_space_mm", std::to_string(torch_error[0]));
  RecordProperty("torch_error_look_ahead_mm", std::to_string(torch_error[1]));
  // Image space: the stripe point stays on the seam, but without turning the
  // tool the torch, fixed 25 mm behind in the tool frame, drifts off the curve.
  EXPECT_GT(torch_error[0], 1.0);
  EXPECT_LT(torch_error[1], 0.3);  // look-ahead: on the seam
}

// Each measured point carries its frame's noise; the torch is steered onto the
// path fitted through the points around it, not onto the nearest two, so it
// copies less of that noise, and the quadratic adds no bias on a tight curve.
TEST(HybridServo, LookAheadSmoothsTheMeasuredPath) {
  double rms[2] = {0, 0};
  for (int m = 0; m < 2; ++m) {
    Cell cell;
    const Vec3 k = cell.k, lateral = Vec3::UnitZ().cross(cell.k);
    const double radius = 50, turn = M_PI / 6;  // 30°: the stripe, not turned, still crosses the seam
    cell.seam = [=](double s) {
      if (s < 20) return Vec3(s * k);
      const double phi = std::min(s - 20, turn * radius) / radius;
      const Vec3 end = 20 * k + radius * std::sin(phi) * k + radius * (1 - std::cos(phi)) * lateral;
      const double beyond = std::max(0.0, s - 20 - turn * radius);
      return Vec3(end + beyond * (std::cos(phi) * k + std::sin(phi) * lateral));
    };
    const auto taught = cell.observe();
    ASSERT_TRUE(taught);
    ServoSettings st = settings_for(cell, ServoMode::look_ahead, 10.0);
    st.path_smoothing_mm = m == 0 ? 0.0 : 3.0;
    st.torch_tcp = cell.w_T_e.inverse() * Vec3(cell.w_T_e * taught->point_ee - 25 * k);
    HybridServo servo(cell.sensor, st);
    servo.teach(taught->pixel);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.5);  // px, each axis
    Pose executed = Pose::Identity();
    double sum2 = 0;
    int n = 0;
    for (int i = 0; i < 250; ++i) {  // 100 mm at 10 mm/s: the torch through the curve
      Feature f = cell.observe().value_or(Feature{});
      if (f.valid) {
        f.pixel += Vec2(noise(rng), noise(rng));
        const geometry::RayHit hit = cell.sensor.pixel_to_end_effector(f.pixel);
        f.valid = bool(hit);
        if (hit) f.point_ee = hit.point;
      }
      const StepResult r = servo.step(f, executed, cell.w_T_e);
      executed = r.move.as_pose();
      cell.w_T_e = cell.w_T_e * executed;
      if (i > 60) {  // on the path (the torch reaches the first measured point at 25 mm)
        const Vec3 torch = cell.w_T_e * st.torch_tcp;
        const double lat = cell.distance_to_seam(torch);
        sum2 += lat * lat + torch.z() * torch.z();
        ++n;
      }
    }
    rms[m] = std::sqrt(sum2 / n);
  }
  RecordProperty("torch_rms_raw_path_mm", std::to_string(rms[0]));
  RecordProperty("torch_rms_smoothed_path_mm", std::to_string(rms[1]));
  EXPECT_LT(rms[1], 0.7 * rms[0]);
  EXPECT_LT(rms[1], 0.1);
}

// Kp = 2.5 (it satisfies the continuous-time (49), but the sampled loop has
// |1 - Kp| > 1: the image error overshoots and grows) must end at the safety
// limit, never run away.
TEST(HybridServo, UnstableGainsEndInALimitHold) {
  Cell cell;
  const Vec3 k = cell.k, lateral = Vec3::UnitZ().cross(cell.k);
  cell.seam = [k](double s) { return Vec3(s * k); };
  ServoSettings st = settings_for(cell, ServoMode::image_space, 3.0);
  st.gains.kp = 2.5 * geometry::Mat3::Identity();
  st.max_correction_step_mm = 100;  // no output clamp: the gate is what stops it
  HybridServo servo(cell.sensor, st);
  servo.teach(cell.observe()->pixel);
  cell.w_T_e.pretranslate(1.0 * lateral);
  SafetyLimits limits;
  limits.max_correction_mm = 10;
  limits.max_step_correction_mm = 100;  // the accumulated limit is the one under test
  limits.max_step_mm = 100;
  limits.action = LimitAction::hold;
  SafetyGate gate(limits);
  Pose executed = Pose::Identity();
  bool held = false;
  double max_offset = 0;
  for (int i = 0; i < 200 && !held; ++i) {
    const auto f = cell.observe();
    if (!f) break;
    StepResult r = servo.step(*f, executed);
    held = is_hold(gate.check(r.move, r.correction, 0.04));
    executed = r.move.as_pose();
    cell.w_T_e = cell.w_T_e * executed;
    max_offset = std::max(max_offset, gate.accumulated_correction().norm());
  }
  EXPECT_TRUE(held);
  EXPECT_LE(max_offset, 10.0 + 1e-9);
}
