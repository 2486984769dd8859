// Outside corner: a convex corner between two straight plates (corner_joint.hpp),
// included angle 30-170 degrees in 3-D; the seam is the apex, the plates' lines' intersection.
#pragma once

#include "seamtrack/vision/corner_joint.hpp"
#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

class OutsideCornerLocator final : public JointLocator {
public:
  OutsideCornerLocator(const VisionSettings& config, int width);  // allocates
  bool locate(const LocatorInput& in, FrameResult& out) noexcept override;

private:
  CornerJoint corner_;
};

}  // namespace seamtrack::vision
