// Fillet / T-joint: a concave corner between two straight plates (corner_joint.hpp),
// included angle 30-165 degrees in 3-D (a plausibility bound around the catalogue's
// 60-135: through an uncalibrated sensor the angle is nominal); the root is the plates'
// lines' intersection, with a gap too (the web face's line on the flange).
#pragma once

#include "seamtrack/vision/corner_joint.hpp"
#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

class FilletLocator final : public JointLocator {
public:
  FilletLocator(const VisionSettings& config, int width);  // allocates
  bool locate(const LocatorInput& in, FrameResult& out) noexcept override;

private:
  void measure_gap(const LocatorInput& in, const geometry::Vec2& root, const Line2* lines,
                   FrameResult& out) const noexcept;

  FeatureSettings cfg_;
  CornerJoint corner_;
};

}  // namespace seamtrack::vision
