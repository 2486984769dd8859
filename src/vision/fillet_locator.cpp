#include "seamtrack/vision/fillet_locator.hpp"

#include <cmath>

#include "seamtrack/vision/joint_measure.hpp"
#include "seamtrack/vision/stripe_pieces.hpp"

namespace seamtrack::vision {

using geometry::Vec2;

namespace {
constexpr double kCornerBlurPx = 2.0;  // measure_gap: the stripe's blur at the root, px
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
// towards the corner, above the flange's 3-D line is the gap; 0 when it ends within the
// stripe's blur of the flange's line or past it.
void FilletLocator::measure_gap(const LocatorInput& in, const Vec2& root, const Line2* lines,
                                FrameResult& out) const noexcept {
  const double tol = kPlateCentreInliers * cfg_.ransac_inlier_px;
  Vec2 tip[2];
  const double reach[2] = {plate_reach(in.measured, lines, 0, root, tol, tip[0]),
                           plate_reach(in.measured, lines, 1, root, tol, tip[1])};
  const int web = reach[0] > reach[1] ? 0 : 1;
  const Line2 &w = lines[web], &flange = lines[1 - web];
  const Vec2 end = piece_end(in.frame, w, w.foot(tip[web]), web == 0 ? 1 : -1, in.background);
  // Its height above the flange's line towards the web: without a gap the web's light runs
  // on into the flange's stripe and ends at or past the root.
  const double towards_web = flange.distance(w.foot(tip[web])) > 0 ? 1.0 : -1.0;
  if (towards_web * flange.distance(end) <= kCornerBlurPx) {
    out.gap_mm = 0;
    return;
  }
  measure_fillet_gap(in.sensor, end, lines[1 - web], out);
}

}  // namespace seamtrack::vision
