#include "seamtrack/vision/outside_corner_locator.hpp"

namespace seamtrack::vision {

namespace {
constexpr CornerFamily kOutsideCorner{
    Bend::convex,
    30 * kDegree,
    170 * kDegree,
    "outside corner: no corner that two straight plates explain",
    "outside corner: the corner is a valley (a fillet or groove, not an outside corner)",
    "outside corner: the plates' included angle is outside 30-170 degrees",
    "outside corner: the stripe turns back parallel to one plate beyond the other (a raised block)"};
}  // namespace

OutsideCornerLocator::OutsideCornerLocator(const VisionSettings& config, int width) : corner_(config.features, width) {}

bool OutsideCornerLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  Corner corner;
  Line2 lines[2];
  if (!corner_.locate(in, kOutsideCorner, corner, lines, out)) return false;
  add_feature(out, FeatureName::root, corner.uv, corner.confidence);
  out.seam.uv = corner.uv;
  return true;
}

}  // namespace seamtrack::vision
