// What the simulator's ground truth says a frame should give: shared by the
// accuracy tests and the random-scene evaluation.
#pragma once

#include <algorithm>
#include <cstddef>

#include "seamtrack/sim/renderer.hpp"

namespace seamtrack::test {

// Is the stripe lit over the joint? Dirt (reflectance 0.1) or a dropout can darken it
// there: the brightest ground-truth stripe within 4 columns of each lit feature must reach 40.
inline bool lit_over_joint(const sim::GroundTruth& gt) {
  constexpr int kReach = 4;
  constexpr float kLit = 40;
  for (const auto& fp : gt.features) {
    if (!fp.defined || !fp.on_stripe) continue;
    float best = 0;
    for (int u = static_cast<int>(fp.pixel.x()) - kReach; u <= static_cast<int>(fp.pixel.x()) + kReach; ++u)
      if (u >= 0 && u < static_cast<int>(gt.centre_intensity.size()))
        best = std::max(best, gt.centre_intensity[static_cast<std::size_t>(u)]);
    if (best < kLit) return false;
  }
  return true;
}

// The seam point is in the image and the stripe lit over the joint; the point itself may be
// hidden (a lap root behind its edge face: inferred from the lines).
inline bool seam_lit(const sim::GroundTruth& gt) {
  return gt.seam_point.defined && gt.seam_point.in_image && lit_over_joint(gt);
}

// The frame has a seam the extractor should find: defined, in the image, every point it is
// built from seen (no dropout, no arc glare there: `joint_visible`) and the stripe lit over the joint.
inline bool seam_visible(const sim::GroundTruth& gt) { return seam_lit(gt) && gt.joint_visible; }

}  // namespace seamtrack::test
