#include "seamtrack/vision/fillet_locator.hpp"

#include <cmath>

#include "seamtrack/vision/joint_measure.hpp"
#include "seamtrack/vision/stripe_pieces.hpp"

namespace seamtrack::vision {

using geometry::Vec2;

namespace {
constexpr double kReachesCornerPx = 4.0;  // measure_gap: a web whose centres come this close to the root: no gap
constexpr CornerFamily kFillet{Bend::concave,
                               30 * kDegree,
                               165 * kDegree,
                               "fillet: no corner that two straight plates explain",
                               "fillet: the corner bulges towards the camera (an outside corner, not a fillet)",
                               "fillet: the plates' included angle is outside 30-165 degrees",
                               "fillet: the stripe turns back parallel to one plate beyond the other (a raised block)"};
}  // namespace

FilletLocator::FilletLocator(const VisionSettings& config, int width)
    : cfg_(config.features), corner_(config.features, width) {}

bool FilletLocator::locate(const LocatorInput& in, FrameResult& out) noexcept {
  Corner corner;
  Line2 lines[2];
  if (!corner_.locate(in, kFillet, corner, lines, out)) return false;
  add_feature(out, FeatureName::root, corner.uv, corner.confidence);
  out.seam.uv = corner.uv;
  measure_gap(in, corner.uv, lines, out);
  return true;
}

// The web: the plate whose centres stop short of the corner (with a gap its end stands
// off the flange, which runs on under it). Its end, where its brightness falls to half
// towards the corner, above the flange's 3-D line is the gap; 0 when the web's centres
// reach the corner.
void FilletLocator::measure_gap(const LocatorInput& in, const Vec2& root, const Line2* lines,
                                FrameResult& out) const noexcept {
  const double tol = kPlateCentreInliers * cfg_.ransac_inlier_px;
  Vec2 tip[2];
  const double reach[2] = {plate_reach(in.measured, lines, 0, root, tol, tip[0]),
                           plate_reach(in.measured, lines, 1, root, tol, tip[1])};
  const int web = reach[0] > reach[1] ? 0 : 1;
  if (reach[web] <= kReachesCornerPx) {
    out.gap_mm = 0;
    return;
  }
  const Vec2 end = piece_end(in.frame, lines[web], lines[web].foot(tip[web]), web == 0 ? 1 : -1, in.background);
  measure_fillet_gap(in.sensor, end, lines[1 - web], out);
}

}  // namespace seamtrack::vision
