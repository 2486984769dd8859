#include "seamtrack/config/control_config.hpp"

#include <string>

#include "keys.hpp"

namespace seamtrack::config {
namespace {

using Ctl = control::ControlSettings;
using Servo = control::ServoSettings;
using Gains = control::ServoGains;
using Limits = control::SafetyLimits;

auto vec3() {
  return [](const Node& n, geometry::Vec3& v) {
    n.expect_sequence(3);
    v = {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
  };
}

auto gain() {
  return [](const Node& n, geometry::Mat3& m) { m = parse_gain(n); };
}

auto frames() {
  return [](const Node& n, int& v) {
    v = n.as<int>();
    if (v < 1 || v > 1000) n.fail("must be in [1, 1000] frames");
  };
}

double non_negative(const Node& n) {
  const double v = n.as<double>();
  if (v < 0) n.fail("must not be negative");
  return v;
}

Section<Ctl> make_control_section() {
  // The servo clamps its own output to the gate's per-step correction limit: they change together.
  Key<Ctl> step_correction = field("limits.max_step_correction_mm", at<&Ctl::limits, &Limits::max_step_correction_mm>(),
                                   positive(), "0.1", Apply::live);
  step_correction.copy = [](const Ctl& from, Ctl& to) {
    to.limits.max_step_correction_mm = from.limits.max_step_correction_mm;
    to.servo.max_correction_step_mm = from.servo.max_correction_step_mm;
  };
  Section<Ctl> table{"control", {}, {}};
  table.keys = {
      field("mode", at<&Ctl::servo, &Servo::mode>(),
            named(control::parse_servo_mode, "expected image_space or look_ahead"), "image_space"),
      field("speed_mm_s", at<&Ctl::servo, &Servo::speed_mm_s>(), number_in(0, 200), "3", Apply::live),
      field("kp", at<&Ctl::servo, &Servo::gains, &Gains::kp>(), gain(), "0.5", Apply::live),
      field("ki", at<&Ctl::servo, &Servo::gains, &Gains::ki>(), gain(), "[0.05, 0.01, 0.02]", Apply::live),
      field("kd", at<&Ctl::servo, &Servo::gains, &Gains::kd>(), gain(), "0", Apply::live),
      field("integral_limit_mm", at<&Ctl::servo, &Servo::gains, &Gains::integral_limit_mm>(), positive(), "0.5",
            Apply::live),
      field(
          "fit_points", at<&Ctl::servo, &Servo::fit_points>(),
          [](const Node& n, int& v) {
            v = n.as<int>();
            if (v < 2 || v > control::HybridServo::kMaxPoints)
              n.fail("must be in [2, " + std::to_string(control::HybridServo::kMaxPoints) + "]");
          },
          "8"),
      field(
          "travel_direction", at<&Ctl::servo, &Servo::travel_direction>(),
          [](const Node& n, geometry::Vec3& v) {
            vec3()(n, v);
            if (v.norm() < 1e-9) n.fail("must not be the zero vector");
          },
          "[0, 1, 0]"),
      field("torch_tcp", at<&Ctl::servo, &Servo::torch_tcp>(), vec3(), "[0, 0, 0]"),
      field("capture_mm", at<&Ctl::servo, &Servo::capture_mm>(), positive(), "5", Apply::live),
      field("path_gate_mm", at<&Ctl::servo, &Servo::path_gate_mm>(), positive(), "1.0", Apply::live),
      field("path_reacquire_mm", at<&Ctl::servo, &Servo::path_reacquire_mm>(), positive(), "15", Apply::live),
      field(
          "path_smoothing_mm", at<&Ctl::servo, &Servo::path_smoothing_mm>(),
          [](const Node& n, double& v) { v = non_negative(n); }, "3", Apply::live),
      field("limits.max_step_mm", at<&Ctl::limits, &Limits::max_step_mm>(), positive(), "2.0", Apply::live),
      field("limits.max_step_deg", at<&Ctl::limits, &Limits::max_step_deg>(), positive(), "0.5", Apply::live),
      step_correction,
      field("limits.max_speed_mm_s", at<&Ctl::limits, &Limits::max_speed_mm_s>(), positive(), "50", Apply::live),
      field("limits.max_correction_mm", at<&Ctl::limits, &Limits::max_correction_mm>(), positive(), "20", Apply::live),
      field("limits.max_correction_deg", at<&Ctl::limits, &Limits::max_correction_deg>(), positive(), "10",
            Apply::live),
      field("limits.action", at<&Ctl::limits, &Limits::action>(),
            named(control::parse_limit_action, "expected clip or hold"), "clip", Apply::live),
      // The box is one value: both corners, and min below max.
      custom<Ctl>(
          "limits.envelope.min",
          [](const Node& box, Ctl& c) {
            c.limits.envelope_enabled = true;
            vec3()(box.at("min"), c.limits.envelope_min);
          },
          "none"),
      custom<Ctl>(
          "limits.envelope.max",
          [](const Node& box, Ctl& c) {
            vec3()(box.at("max"), c.limits.envelope_max);
            if ((c.limits.envelope_min.array() >= c.limits.envelope_max.array()).any())
              box.fail("min must be below max on every axis");
          },
          "none"),
      field("hold_after_missing", at<&Ctl::hold_after_missing>(), frames(), "10", Apply::live),
      field("teach_frames", at<&Ctl::teach_frames>(), frames(), "10"),
      field("teach_max_spread_px", at<&Ctl::teach_max_spread_px>(), positive(), "1.0"),
  };
  table.finish = [](const Node&, Ctl& c) { c.servo.max_correction_step_mm = c.limits.max_step_correction_mm; };
  return table;
}

}  // namespace

const Section<Ctl>& control_section() {
  static const Section<Ctl> s = make_control_section();
  return s;
}

geometry::Mat3 parse_gain(const Node& n) {
  if (n.is_scalar()) return non_negative(n) * geometry::Mat3::Identity();
  n.expect_sequence();
  if (n.size() == 3 && n[0].is_scalar()) {
    geometry::Vec3 d;
    for (std::size_t i = 0; i < 3; ++i) d[Eigen::Index(i)] = non_negative(n[i]);
    return d.asDiagonal();
  }
  if (n.size() != 3) n.fail("a gain is a number, three numbers (diagonal) or a 3x3 matrix");
  geometry::Mat3 m;
  for (std::size_t i = 0; i < 3; ++i) {
    const Node row = n[i];
    row.expect_sequence(3);
    for (std::size_t j = 0; j < 3; ++j) m(Eigen::Index(i), Eigen::Index(j)) = row[j].as<double>();
  }
  return m;
}

Ctl parse_control(const Node& node) { return read_section(control_section(), node); }

template void parse_section(const Section<Ctl>&, const Node&, Ctl&, Notes&);
template Ctl with_value(const Section<Ctl>&, const Ctl&, const Key<Ctl>&, const std::string&, const std::string&);

}  // namespace seamtrack::config
