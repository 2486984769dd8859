// Multi-pass joint (§5.2, geometric centre): a groove below the plates' line between two
// top edges (each plate's line meets its wall's), the gravity centre (32) of the profile
// between the edges against the line joining them, and its foot on that line as the seam
// point. Refuses what is not such a groove: a profile above the plates (a raised block),
// too shallow or implausibly wide in 3-D, an edge missing, too much of it unseen.
#pragma once

#include <cstdint>
#include <vector>

#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

class MultiPassLocator final : public JointLocator {
public:
  MultiPassLocator(const VisionSettings& config, int width);  // allocates
  bool locate(const LocatorInput& in, FrameResult& out) noexcept override;

private:
  // The top edge on one side (dir -1: left): the plate's line beyond the border
  // meets the wall's; false when either has too few points.
  bool top_edge(const Polyline& m, const Line2& main, double sign, double border_u, double mid_u, int dir,
                geometry::Vec2& edge) noexcept;

  FeatureSettings cfg_;
  std::vector<std::uint8_t> mask_;  // the points of one fit
  bool folded_ = false;             // top_edge: a wall's columns do not show the wall
};

}  // namespace seamtrack::vision
