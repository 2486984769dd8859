#include "seamtrack/vision/joint_classifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "seamtrack/vision/corner_fit.hpp"

namespace seamtrack::vision {

namespace {
// Score lost per fitted piece beyond two (a V-groove's four lines explain a fillet's
// stripe as well as its two do).
constexpr double kPiecePenalty = 0.01;
// The winner must beat a reading of another family with a different seam point by this
// much, else the frame is ambiguous.
constexpr double kMargin = 0.03;
// Readings whose seam points are this close agree (px).
constexpr double kSameSeamPx = 2.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
// A lap's plates are parallel: one whose plates bend by more than this (3-D, deg) is a
// fillet's or an outside corner's step (a root gap, a corner's edge) when such a reading
// exists. Only a fallback, since real laps read with a placeholder calibration bend by
// up to 44 deg (simulated fillets and outside corners bend by 30 deg or more).
constexpr double kMaxLapBendDeg = 20;
constexpr double kProbeAlongPx = 50;  // along a plate's line for its 3-D direction

// The 3-D angle between the first and last plates of the explanation, deg (0 when
// they do not triangulate).
double plate_bend_deg(const geometry::SensorModel& sensor, const Explanation& ex) noexcept {
  const auto a0 = sensor.pixel_to_camera(ex.first.at(-kProbeAlongPx)),
             a1 = sensor.pixel_to_camera(ex.first.at(kProbeAlongPx));
  const auto b0 = sensor.pixel_to_camera(ex.last.at(-kProbeAlongPx)),
             b1 = sensor.pixel_to_camera(ex.last.at(kProbeAlongPx));
  if (!a0 || !a1 || !b0 || !b1) return 0;
  const geometry::Vec3 a = a1.point - a0.point, b = b1.point - b0.point;
  const double n = a.norm() * b.norm();
  return n > 0 ? std::acos(std::clamp(a.dot(b) / n, -1.0, 1.0)) * 180 / std::numbers::pi : 0.0;
}
}  // namespace

JointClassifier::JointClassifier(const VisionSettings& config, int width, Factory make)
    : validator_(config, width),
      explainer_(config.features, width),
      window_px_(kCornerWindowArms * config.features.d2_step_px) {
  for (std::size_t i = 0; i < kFamilies.size(); ++i) locators_[i] = make(kFamilies[i], config, width);
}

void JointClassifier::save(const FrameResult& out, Reading& r) noexcept {
  r.features = out.features, r.feature_count = out.feature_count, r.seam = out.seam;
  r.gap_mm = out.gap_mm, r.width_mm = out.width_mm, r.mismatch_mm = out.mismatch_mm, r.area_mm2 = out.area_mm2;
}

void JointClassifier::restore(const Reading& r, FrameResult& out) noexcept {
  out.features = r.features, out.feature_count = r.feature_count, out.seam = r.seam;
  out.gap_mm = r.gap_mm, out.width_mm = r.width_mm, out.mismatch_mm = r.mismatch_mm, out.area_mm2 = r.area_mm2;
}

void JointClassifier::fix(JointType family) noexcept {
  fixed_ = -1;
  for (std::size_t i = 0; i < kFamilies.size(); ++i)
    if (kFamilies[i] == family) fixed_ = static_cast<int>(i);
}

bool JointClassifier::locate(const LocatorInput& in, FrameResult& out) noexcept {
  // Every family's validated reading; the stretch of stripe they span together.
  double lo = kInf, hi = -kInf;
  bool any_firm = false;
  int readings = 0;
  for (std::size_t i = 0; i < kFamilies.size(); ++i) {
    Reading& r = readings_[i];
    r.score = -1;
    if (fixed_ >= 0 && static_cast<int>(i) != fixed_) continue;
    out.feature_count = 0;
    out.status = Status::ok;
    out.gap_mm = out.width_mm = out.mismatch_mm = out.area_mm2 = kNaN;
    if (!locators_[i]->locate(in, out) || !validator_.check(in, kFamilies[i], out)) continue;
    r.break_count = feature_breaks(out, r.breaks.data());
    save(out, r);
    r.score = 0;
    r.fallback = kFamilies[i] == JointType::lap && validator_.explanation().both_sides &&
                 plate_bend_deg(in.sensor, validator_.explanation()) > kMaxLapBendDeg;
    any_firm = any_firm || !r.fallback;
    ++readings;
    lo = std::min(lo, r.breaks[0] - window_px_);
    hi = std::max(hi, r.breaks[static_cast<std::size_t>(r.break_count - 1)] + window_px_);
  }
  // Each reading scored over that same stretch: a reading elsewhere on the stripe must
  // also explain the other's joint with its straight pieces, and points a reading leaves
  // out (next to its breaks) count against it.
  const double* u = in.measured.u.data();
  const double* e = u + in.measured.size;
  const auto total = static_cast<double>(std::upper_bound(u, e, hi) - std::lower_bound(u, e, lo));
  int best = -1;
  for (std::size_t i = 0; i < kFamilies.size(); ++i) {
    Reading& r = readings_[i];
    if (r.score >= 0 && r.fallback && any_firm) r.score = -1;
    if (r.score < 0) continue;
    if (readings == 1) {  // nothing to compare with
      best = static_cast<int>(i);
      break;
    }
    const Explanation ex = explainer_.explain_between(in.measured, r.breaks.data(), r.break_count, lo, hi);
    r.score = (total > 0 ? ex.fraction * ex.points / total : 0.0) - kPiecePenalty * std::max(0, ex.pieces - 2);
    if (best < 0 || r.score > readings_[static_cast<std::size_t>(best)].score) best = static_cast<int>(i);
  }
  out.feature_count = 0;
  if (best < 0) {
    out.joint = JointType::none;
    return no_features(out, "auto: no family of the catalogue explains the stripe");
  }
  const Reading& b = readings_[static_cast<std::size_t>(best)];
  for (std::size_t i = 0; i < kFamilies.size(); ++i) {
    const Reading& r = readings_[i];
    if (static_cast<int>(i) == best || r.score < 0) continue;
    if (r.score > b.score - kMargin && (r.seam.uv - b.seam.uv).norm() > kSameSeamPx) {
      out.joint = JointType::none;
      return no_features(out, "auto: two families explain the stripe equally well");
    }
  }
  restore(b, out);
  out.joint = kFamilies[static_cast<std::size_t>(best)];
  out.status = Status::ok;
  out.reason = "";
  return true;
}

}  // namespace seamtrack::vision
