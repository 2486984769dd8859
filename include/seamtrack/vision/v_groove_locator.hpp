// V-groove joints (Y: root face, root opening, high-low; U: a rounded root).
//
// VGrooveLocator, on the second difference's turning points: the root is the deep
// turning point on the groove side (nearest desired_uv when set, §6.3), the edges the
// strongest opposite-curvature turning points at least a fit's length away on each
// side, refined as the intersections of four lines; the seam point is the middle of
// the root opening where the walls end (groove_root.hpp). A wall too short in columns
// to fit (steep, or its columns lost to the chain filter) is fitted again with cuts
// across it (WallRowCuts), accepted only with all three corners refined and firm. An
// open root narrower than the high-low step could hide is read as closed; an open
// root whose ends are not level with the plates' step (a wall's end found short) is
// refused. The walls must be straight down to the root and the groove's 3-D shape plausible. Walls that are not straight,
// or an edge too close to the root to fit: a rounded root (UGrooveLocator); without an
// edge on one side, a single bevel (BevelLocator); failing that, or without turning
// points, the root alone where two straight sides meet in a valley (scanned), at half
// confidence.
//
// VGrooveBorderLocator, on the geometric centre's candidates: the borders b1, b2 and
// the groove bottom refined the same way.
#pragma once

#include <cstdint>
#include <vector>

#include "seamtrack/vision/bevel_locator.hpp"
#include "seamtrack/vision/corner_fit.hpp"
#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/settings.hpp"
#include "seamtrack/vision/u_groove_locator.hpp"

namespace seamtrack::vision {

// A steep wall spans few columns but many rows: its centres measured by row cuts,
// appended to the measured ones, so the wall's line is fitted from enough points.
class WallRowCuts {
public:
  WallRowCuts(const VisionSettings& config, int width);  // allocates
  // in.measured plus row-cut centres on the steep walls between the coarse corners
  // (ordered along u); false when no wall is steep.
  bool augment(const LocatorInput& in, const geometry::Vec2* coarse, int count) noexcept;
  const Polyline& points() const noexcept { return pts_; }

private:
  StripeSettings stripe_;
  int excl_;
  Polyline pts_;
  std::vector<float> scratch_;
  std::vector<std::uint8_t> column_;  // a column cut's pixels
  float taps_[31] = {};
  int radius_ = 0;
};

class VGrooveLocator final : public JointLocator {
public:
  VGrooveLocator(const VisionSettings& config, int width);  // allocates
  bool locate(const LocatorInput& in, FrameResult& out) noexcept override;

private:
  bool scanned_root(const LocatorInput& in, const char* why, FrameResult& out) noexcept;
  int scan_groove_root(const LocatorInput& in) const noexcept;

  FeatureSettings cfg_;
  CornerRefiner refiner_;
  WallRowCuts rows_;
  UGrooveLocator u_groove_;
  BevelLocator bevel_;
};

class VGrooveBorderLocator final : public JointLocator {
public:
  VGrooveBorderLocator(const VisionSettings& config, int width);  // allocates
  bool locate(const LocatorInput& in, FrameResult& out) noexcept override;

private:
  FeatureSettings cfg_;
  CornerRefiner refiner_;
  WallRowCuts rows_;
};

}  // namespace seamtrack::vision
