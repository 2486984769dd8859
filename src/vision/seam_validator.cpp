#include "seamtrack/vision/seam_validator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "seamtrack/vision/corner_fit.hpp"

namespace seamtrack::vision {

using geometry::Vec2;
using geometry::Vec3;

namespace {
// The stripe explained on each side of the features, in second-difference arms: the
// plates next to the joint, short enough that a curved member or a second joint
// further along does not count against it.
constexpr int kContinuityArms = 8;
// Shares of that stripe the family's straight pieces must explain (tuning scenes:
// right readings 0.9-1.0; a ridge read as a groove, glare, a reflection below 0.6).
constexpr double kMinExplained = 0.75;
// A feature's distance from the stripe: within this many neighbour-criterion jumps of
// a measured centre, or of the chord across the hole it lies in (sim laps: a hidden root
// 7-10 px from the lower plate's visible end).
constexpr double kReachJumps = 4.0;  // a hidden lap root: twice this from its step
// A step: consecutive centres this many neighbour-criterion jumps off the stripe's
// running slope (over kSlopePoints points; a steep wall keeps its slope).
constexpr double kStepJumps = 3.0;
constexpr std::size_t kSlopePoints = 3;
// Included angles (3-D, in the laser plane) a family can show, with margin for tilt
// and roll: V-grooves 20-100 deg nominal; fillets 60-135 deg; butt plates in one plane.
constexpr double kMinGrooveAngle = 10, kMaxGrooveAngle = 170;
constexpr double kMinFilletAngle = 40, kMaxFilletAngle = 160;
constexpr double kMaxButtBend = 20;
// A butt's high-low is at most this many times its gap along the plates; a larger
// offset across a break is a lap's step (from its edge to where the lower plate is
// first seen: occlusion, laser shadow) (real frames: a butt gap 10 px with 11 px
// high-low; lap steps 18-75 px over 0-5 px; simulated: laps 30 px over 17).
constexpr double kMaxButtStepRatio = 1.0;
// Below this a step across a break is no step (a closed butt seam's line), mm.
constexpr double kMinStepMm = 0.3;
// The catalogue's largest butt gap (3 mm) with margin, mm along the plates: a longer
// dark stretch is dirt or a dropout, not a gap (through the laser plane: nominal on
// frames read with a placeholder calibration).
constexpr double kMaxButtGapMm = 3.5;
// The stripe at the joint at least this share of the whole stripe's median amplitude:
// a reflection or ghost line is dimmer (simulated: 0.25).
constexpr double kMinAmplitudeShare = 0.4;
constexpr double kProbePx = 50;     // along a plate line for its 3-D direction
constexpr double kMinStepPx = 2.0;  // a lap's edge above its root, px

double degrees(const Vec3& a, const Vec3& b) noexcept {
  const double n = a.norm() * b.norm();
  return n > 0 ? std::acos(std::clamp(a.dot(b) / n, -1.0, 1.0)) * 180 / std::numbers::pi : 0.0;
}
}  // namespace

double seam_confidence(const FrameResult& out) noexcept {
  double conf = 1;
  for (std::size_t i = 0; i < out.feature_count; ++i) conf = std::min(conf, out.features[i].confidence);
  return conf;
}

SeamValidator::SeamValidator(const VisionSettings& config, int width)
    : min_confidence_(config.min_confidence),
      reach_px_(kReachJumps * config.stripe.neighbour_max_jump_px),
      jump_px_(kStepJumps * config.stripe.neighbour_max_jump_px),
      window_px_(kContinuityArms * config.features.d2_step_px),
      min_segment_points_(config.features.min_segment_points),
      d2_step_px_(config.features.d2_step_px),
      explainer_(config.features, width) {
  amplitudes_.assign(static_cast<std::size_t>(width), 0);
}

// Within reach of the measured centre line: of a measured centre (a hidden lap root
// next to the lower plate's end), or of the chord between the centres that bracket p
// along u (a gap, a root opening), never in glare hundreds of px away.
bool SeamValidator::on_stripe(const Polyline& m, const Vec2& p) const noexcept {
  if (m.size == 0) return false;
  const double* u = m.u.data();
  const auto k = static_cast<std::size_t>(std::lower_bound(u, u + m.size, p.x()) - u);
  for (std::size_t i = static_cast<std::size_t>(std::lower_bound(u, u + m.size, p.x() - reach_px_) - u);
       i < m.size && u[i] <= p.x() + reach_px_; ++i)
    if ((Vec2(u[i], m.v[i]) - p).norm() <= reach_px_) return true;
  const Vec2 a = k > 0 ? Vec2(u[k - 1], m.v[k - 1]) : Vec2(u[0], m.v[0]);
  const Vec2 b = k < m.size ? Vec2(u[k], m.v[k]) : a;
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm() <= reach_px_ + 0.5 * std::sqrt(len2);
}

bool SeamValidator::check(const LocatorInput& in, JointType joint, FrameResult& out) noexcept {
  explanation_ = {};
  out.seam.confidence = seam_confidence(out);
  if (out.seam.confidence < min_confidence_) return no_features(out, "seam confidence below vision.min_confidence");
  const Feature* le = out.find(FeatureName::left_edge);
  const Feature* re = out.find(FeatureName::right_edge);
  const bool edges = le && re && on_stripe(in.measured, le->uv) && on_stripe(in.measured, re->uv);
  // Between two edges on the stripe (a gap's or a groove's middle, §5.2's centre foot).
  const auto between_edges = [&](const Vec2& p) {
    const Vec2 a = le->uv, ab = re->uv - le->uv;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-9), 0.0, 1.0);
    return (p - (a + t * ab)).norm() <= reach_px_;
  };
  const auto reached = [&](const Vec2& p) { return on_stripe(in.measured, p) || (edges && between_edges(p)); };
  // A lap's root may be hidden under its edge: lap_implausible checks it against the step.
  const auto hidden = [&](const Feature& f) { return joint == JointType::lap && f.name == FeatureName::root; };
  for (std::size_t i = 0; i < out.feature_count; ++i) {
    if (!hidden(out.features[i]) && !reached(out.features[i].uv))
      return no_features(out, "a feature lies off the measured stripe (glare or a reflection, not the surface)");
  }
  if (joint != JointType::lap && !reached(out.seam.uv))
    return no_features(out, "the seam point lies off the measured stripe");
  double breaks[kMaxFeatures + 1];
  const int n = feature_breaks(out, breaks);
  explanation_ = explainer_.explain(in.measured, breaks, n, window_px_);
  if (!explanation_.both_sides) return no_features(out, "the stripe does not continue on both sides of the joint");
  // Inside a groove's edges lie its own shape (a rounded root, beads), which its locator
  // reads; only the plates beyond them must be straight. Elsewhere every piece is.
  const bool groove =
      edges && (joint == JointType::v_groove || joint == JointType::bevel || joint == JointType::multi_pass);
  const bool explained = groove ? std::min(explanation_.first_fraction, explanation_.last_fraction) >= kMinExplained
                                : explanation_.fraction >= kMinExplained;
  if (!explained) return no_features(out, "the stripe around the joint is not the family's straight pieces");
  if (const char* why = stray_step(in.measured, breaks[0] - window_px_, breaks[n - 1] + window_px_, out))
    return no_features(out, why);
  if (dim_at_joint(breaks[0] - window_px_, breaks[n - 1] + window_px_, out))
    return no_features(out, "the stripe at the joint is much dimmer than the rest (a reflection or ghost line)");
  if (const char* why = implausible(in, joint, out)) return no_features(out, why);
  return true;
}

// The median amplitude of the measured columns in [u0, u1] against the whole stripe's.
bool SeamValidator::dim_at_joint(double u0, double u1, const FrameResult& out) noexcept {
  const CentreLine& cl = out.centre;
  // The median over the measured columns c0..c1 (0 with none).
  const auto median = [&](int c0, int c1) {
    std::size_t n = 0;
    for (int c = c0; c <= c1; ++c)
      if (cl.state[static_cast<std::size_t>(c)] == CentreState::measured)
        amplitudes_[n++] = cl.amplitude[static_cast<std::size_t>(c)];
    if (n == 0) return 0.0f;
    const auto mid = amplitudes_.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(amplitudes_.begin(), mid, amplitudes_.begin() + static_cast<std::ptrdiff_t>(n));
    return *mid;
  };
  const float whole = median(cl.first, cl.last);
  const float local =
      median(std::max(cl.first, static_cast<int>(std::ceil(u0))), std::min(cl.last, static_cast<int>(u1)));
  return whole > 0 && local > 0 && local < kMinAmplitudeShare * whole;
}

// A step in the stripe near the joint that none of its features accounts for: another
// joint, or the plate's end, next to a corner read on a straight plate.
const char* SeamValidator::stray_step(const Polyline& m, double u0, double u1, const FrameResult& out) const noexcept {
  const double* u = m.u.data();
  const double* v = m.v.data();
  std::size_t i = static_cast<std::size_t>(std::lower_bound(u, u + m.size, u0) - u);
  for (i = std::max<std::size_t>(i, kSlopePoints); i + 1 < m.size && u[i + 1] <= u1; ++i) {
    const double du = u[i + 1] - u[i];
    const double slope = (v[i] - v[i - kSlopePoints]) / std::max(u[i] - u[i - kSlopePoints], 1.0);
    if (std::abs(v[i + 1] - v[i] - slope * du) <= jump_px_) continue;
    const Vec2 a(u[i], v[i]), ab = Vec2(u[i + 1], v[i + 1]) - a;
    bool explained = false;
    for (std::size_t f = 0; f < out.feature_count && !explained; ++f) {
      const Vec2& p = out.features[f].uv;
      const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-9), 0.0, 1.0);
      explained = (p - (a + t * ab)).norm() <= reach_px_ + 0.5 * ab.norm();
    }
    if (!explained) return "a step in the stripe next to the joint that its features do not explain";
  }
  return nullptr;
}

// The 3-D offset from a to b along the plate of image line `plate` and across it.
bool SeamValidator::offset(const LocatorInput& in, const Line2& plate, const Vec2& a, const Vec2& b, double& along,
                           double& across) const noexcept {
  const auto p0 = in.sensor.pixel_to_camera(plate.at(-kProbePx)), p1 = in.sensor.pixel_to_camera(plate.at(kProbePx));
  const auto x = in.sensor.pixel_to_camera(a), y = in.sensor.pixel_to_camera(b);
  if (!p0 || !p1 || !x || !y) return false;
  const Vec3 d = (p1.point - p0.point).normalized(), e = y.point - x.point;
  along = std::abs(e.dot(d)), across = (e - d * e.dot(d)).norm();
  return true;
}

// A lap: a step down from the upper plate's edge to the root on the lower plate, which
// runs on at the root's depth (parallel plates), unseen between edge and root.
const char* SeamValidator::lap_implausible(const LocatorInput& in, const FrameResult& out) noexcept {
  const Feature* root = out.find(FeatureName::root);
  const Feature* edge = out.find(FeatureName::edge);
  if (!root || !edge) return "lap: no edge or root";
  const auto e = in.sensor.pixel_to_camera(edge->uv), r = in.sensor.pixel_to_camera(root->uv);
  if (!e || !r) return "lap: the features do not triangulate";
  if ((root->uv - edge->uv).norm() < kMinStepPx || r.point.norm() <= e.point.norm())
    return "lap: no step from the edge down to the root";
  // The upper plate is the piece the edge ends (the root may lie on either side of it in u).
  const bool upper_left =
      std::abs(explanation_.first.distance(edge->uv)) <= std::abs(explanation_.last.distance(edge->uv));
  const Line2& lower = upper_left ? explanation_.last : explanation_.first;
  // From the edge to where the lower plate is first seen: mostly down (a step), not
  // along the plates (a butt's gap).
  const double* u = in.measured.u.data();
  const std::size_t n = in.measured.size;
  Vec2 seen_first = root->uv;
  if (upper_left) {
    for (auto i = static_cast<std::size_t>(std::upper_bound(u, u + n, edge->uv.x()) - u); i < n; ++i)
      if (std::abs(lower.distance({u[i], in.measured.v[i]})) <= reach_px_) {
        seen_first = {u[i], in.measured.v[i]};
        break;
      }
  } else {
    for (auto i = static_cast<std::size_t>(std::lower_bound(u, u + n, edge->uv.x()) - u); i-- > 0;)
      if (std::abs(lower.distance({u[i], in.measured.v[i]})) <= reach_px_) {
        seen_first = {u[i], in.measured.v[i]};
        break;
      }
  }
  // The hidden root lies by the step, between the edge and where the lower plate is seen.
  const Vec2 ab = seen_first - edge->uv;
  const double t = std::clamp((root->uv - edge->uv).dot(ab) / std::max(ab.squaredNorm(), 1e-9), 0.0, 1.0);
  if ((root->uv - (edge->uv + t * ab)).norm() > 2 * reach_px_)
    return "lap: the root lies off the step (glare or a reflection, not the surface)";
  double along = 0, across = 0;
  if (!offset(in, lower, edge->uv, seen_first, along, across)) return "lap: the features do not triangulate";
  if (across <= std::max(kMaxButtStepRatio * along, kMinStepMm))
    return "lap: a gap between plates in one plane (a butt), not a step";
  // The lower plate runs on straight beyond the step over a fit window: a groove's wall
  // read as a step meets the far plate within it.
  const double step[2] = {std::min(edge->uv.x(), root->uv.x()), std::max(edge->uv.x(), root->uv.x())};
  const Explanation wide = explainer_.explain(in.measured, step, 2, kCornerWindowArms * d2_step_px_);
  if ((upper_left ? wide.last_fraction : wide.first_fraction) < kMinExplained)
    return "lap: the stripe beyond the root is not one straight lower plate (a groove's wall)";
  // Beyond its edge the upper plate never comes back down to the lower one: a raised
  // block or ridge has a step on each side.
  const double down_tol = std::min(reach_px_, 0.5 * std::abs(lower.distance(edge->uv)));
  int back_down = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool beyond = upper_left ? u[i] < edge->uv.x() - window_px_ : u[i] > edge->uv.x() + window_px_;
    back_down += beyond && std::abs(lower.distance({u[i], in.measured.v[i]})) <= down_tol;
  }
  if (back_down >= min_segment_points_) return "lap: the stripe steps back down to the lower plate (a raised block)";
  // The root is inferred hidden under the edge: no lower surface (a centre on the root's
  // side of the upper plate's line, at least half the step off it) can be seen there.
  const Line2& upper = upper_left ? explanation_.first : explanation_.last;
  const double drop = upper.distance(root->uv);
  const auto below_upper = [&](const Vec2& p) {
    const double d = upper.distance(p);
    return d * drop > 0 && std::abs(d) >= 0.5 * std::abs(drop);
  };
  const double a = std::min(edge->uv.x(), root->uv.x()) + reach_px_;
  const double b = std::max(edge->uv.x(), root->uv.x()) - reach_px_;
  int seen = 0;
  for (std::size_t i = 0; i < in.measured.size; ++i)
    seen += u[i] > a && u[i] < b && below_upper(Vec2(u[i], in.measured.v[i]));
  if (seen >= min_segment_points_) return "lap: the lower plate is seen where the root is inferred hidden";
  return nullptr;
}

// The family's shape in 3-D through the laser plane. Angles and which side is farther
// from the camera hold with any plausible calibration; sizes would not (real frames are
// read with a placeholder one).
const char* SeamValidator::implausible(const LocatorInput& in, JointType joint, const FrameResult& out) noexcept {
  const auto at = [&](const Vec2& p, Vec3& x) {
    const auto h = in.sensor.pixel_to_camera(p);
    if (h) x = h.point;
    return static_cast<bool>(h);
  };
  Vec3 l, r, c;
  const Feature* root = out.find(FeatureName::root);
  const Feature* le = out.find(FeatureName::left_edge);
  const Feature* re = out.find(FeatureName::right_edge);
  // The plates' lines on each side, from the explanation, as points near the joint.
  const Line2& first = explanation_.first;
  const Line2& last = explanation_.last;
  const Vec2 pl = on_line(first, out.seam.uv.x() - kProbePx), pr = on_line(last, out.seam.uv.x() + kProbePx);
  switch (joint) {
    case JointType::v_groove: {
      if (!root) return nullptr;
      const Vec2 a = le ? le->uv : pl, b = re ? re->uv : pr;
      if (!at(a, l) || !at(b, r) || !at(root->uv, c)) return "v-groove: the features do not triangulate";
      if (c.norm() <= 0.5 * (l + r).norm()) return "v-groove: the root is not deeper than its edges (a ridge)";
      const double angle = degrees(l - c, r - c);
      if (angle < kMinGrooveAngle || angle > kMaxGrooveAngle) return "v-groove: the walls' angle is implausible";
      return nullptr;
    }
    case JointType::fillet: {
      if (!root || !at(pl, l) || !at(pr, r) || !at(root->uv, c)) return "fillet: the features do not triangulate";
      if (c.norm() <= 0.5 * (l + r).norm()) return "fillet: the corner is convex (an outside corner, not a fillet)";
      const double angle = degrees(l - c, r - c);
      if (angle < kMinFilletAngle || angle > kMaxFilletAngle) return "fillet: the plates' angle is implausible";
      return nullptr;
    }
    case JointType::butt: {
      Vec3 l1, r1;
      if (!at(first.at(-kProbePx), l) || !at(first.at(kProbePx), l1) || !at(last.at(-kProbePx), r) ||
          !at(last.at(kProbePx), r1))
        return "butt: the plates do not triangulate";
      const double bend = degrees(l1 - l, r1 - r);
      if (bend > kMaxButtBend) return "butt: the plates are not in one plane";
      if (!le || !re) return "butt: no edges";
      double along = 0, across = 0;
      if (!offset(in, first, le->uv, re->uv, along, across)) return "butt: the edges do not triangulate";
      if (across > std::max(kMaxButtStepRatio * along, kMinStepMm))
        return "butt: a step across the break, not a gap (a lap)";
      if (along > kMaxButtGapMm) return "butt: the break is longer than a butt gap (dirt or a dropout)";
      return nullptr;
    }
    case JointType::lap: return lap_implausible(in, out);
    default: return nullptr;
  }
}

}  // namespace seamtrack::vision
