// The checks a located joint must pass before it is reported ok: the seam point's
// confidence, every feature on the measured stripe (not in glare or a reflection), the
// profile continuous and straight-pieced on both sides of the features, and a 3-D
// shape through the laser plane that the family can have (docs/vision.md "Validity").
#pragma once

#include <vector>

#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/profile_explainer.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

// The seam point's confidence: the lowest of its features' (1 with none).
double seam_confidence(const FrameResult& out) noexcept;

class SeamValidator {
public:
  SeamValidator(const VisionSettings& config, int width);  // allocates

  // After `joint`'s locator: sets out.seam.confidence; false with status no_features and
  // a literal reason when a check fails.
  bool check(const LocatorInput& in, JointType joint, FrameResult& out) noexcept;
  // The last check's explanation of the stripe around the features.
  const Explanation& explanation() const noexcept { return explanation_; }

private:
  bool on_stripe(const Polyline& measured, const geometry::Vec2& p) const noexcept;
  const char* stray_step(const Polyline& measured, double u0, double u1, const FrameResult& out) const noexcept;
  float median_amplitude(const CentreLine& cl, int c0, int c1) noexcept;
  bool dim_at_joint(double u0, double u1, const FrameResult& out) noexcept;
  bool unequal_sides(double u0, double u1, const FrameResult& out) noexcept;
  bool offset(const LocatorInput& in, const Line2& plate, const geometry::Vec2& a, const geometry::Vec2& b,
              double& along, double& across) const noexcept;
  const char* lap_implausible(const LocatorInput& in, const FrameResult& out) noexcept;
  const char* implausible(const LocatorInput& in, JointType joint, const FrameResult& out) noexcept;

  double min_confidence_;
  double reach_px_;   // a feature's largest distance from the stripe beyond a hole's chord
  double jump_px_;    // a step off the stripe's running slope between consecutive centres
  double window_px_;  // the explained stripe on each side of the features
  int min_segment_points_;
  int d2_step_px_;
  ProfileExplainer explainer_;
  Explanation explanation_;
  std::vector<float> amplitudes_;  // median_amplitude's scratch
};

}  // namespace seamtrack::vision
