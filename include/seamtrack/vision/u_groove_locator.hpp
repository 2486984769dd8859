// U-grooves (J on both plates): straight walls from the top edges into a rounded
// root. The walls' lines meet well below the stripe, so the root is read from the
// profile itself, in the left plate's frame (3-D, laser plane): with a root opening
// (a hole or a jump in the centres at the bottom) the seam point is the middle of the
// opening between the stripe's two ends there; closed, the bottom of the arc (the
// vertex of a parabola through the deepest centres). The edges: the strongest
// opposite-curvature turning points either side of the deepest centre, refined as the
// intersections of plate and wall lines.
#pragma once

#include <cstdint>
#include <vector>

#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

class UGrooveLocator final : public JointLocator {
public:
  UGrooveLocator(const VisionSettings& config, int width);  // allocates
  bool locate(const LocatorInput& in, FrameResult& out) noexcept override;
  // The U-groove; false with nothing added and the reason in `why` when there is none
  // (also when the walls' lines meet at the stripe: a V).
  bool read(const LocatorInput& in, FrameResult& out, const char*& why) noexcept;

private:
  FeatureSettings cfg_;
  std::vector<std::uint8_t> inliers_;  // RANSAC's
  std::vector<double> x_, h_;          // the bottom's centres in the plate's frame, mm
};

}  // namespace seamtrack::vision
