#include "seamtrack/vision/fillet_locator.hpp"

namespace seamtrack::vision {

namespace {
constexpr CornerFamily kFillet{Bend::concave,
                               30 * kDegree,
                               165 * kDegree,
                               "fillet: no corner that two straight plates explain",
                               "fillet: the corner bulges towards the camera (an outside corner, not a fillet)",
                               "fillet: the plates' included angle is outside 30-165 degrees",
                               "fillet: the stripe turns back parallel to one plate beyond the other (a raised block)"};
}  // namespace

FilletLocator::FilletLocator(const VisionSettings& config, int width) : corner_(config.features, width) {}

bool FilletLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  Corner corner;
  Line2 lines[2];
  if (!corner_.locate(in, kFillet, corner, lines, out)) return false;
  add_feature(out, FeatureName::root, corner.uv, corner.confidence);
  out.seam.uv = corner.uv;
  return true;
}

}  // namespace seamtrack::vision
