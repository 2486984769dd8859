// Butt joint: the widest hole in the stripe is the gap (a jump without a hole is a
// step, not a gap), else a narrow, lone dip of the stripe's band light (a closed seam's
// dark line that left no hole). The plates' pieces beside it are fitted; each ends where
// its brightness along its line falls to half (an open gap is dark; a lit bottom, a
// backing seen through the gap, lies beyond both plates' lines and is passed over), or,
// with a lit gap wall below the end, at the wall's corner with the plate. Where the
// stripe still runs on along the plates' lines through the hole (beyond the ends'
// blurred tails), or the hole is narrower than the blur, the seam is closed (a dark
// line, gap 0, both edges at the line's centre) when at most 0.8 mm wide, else a dark
// band of surface (dirt, a dropout): refused. The seam point is the edges' 3-D
// midpoint, projected. Refused: pieces more than 6 mm apart, a stripe that rises
// between the plates or steps back to the other plate's surface beyond one (a raised
// block). docs/vision.md "Butt".
#pragma once

#include "seamtrack/vision/joint_checks.hpp"
#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/settings.hpp"
#include "seamtrack/vision/stripe_pieces.hpp"

namespace seamtrack::vision {

// The stripe's band across a column (butt_locator.cpp): rows r0 +- half on the stripe,
// its surroundings from `off` rows away on each side.
struct StripeBand {
  int half = 2, off = 6;
  double sigma = 1.3;  // the stripe's across, px (its FWHM / 2.355)
};

class ButtLocator final : public JointLocator {
public:
  ButtLocator(const VisionSettings& config, int width);  // allocates
  bool locate(const LocatorInput& in, FrameResult& out) noexcept override;

private:
  // The centres skip_from..skip_to (a hole's surroundings) are passed over.
  bool find_dark_line(const LocatorInput& in, const StripeBand& band, int& left_end, int& right_start, double& centre,
                      int skip_from, int skip_to) const noexcept;
  double plate_peak(const LocatorInput& in, const StripePieces& p) const noexcept;
  bool rises_between(const LocatorInput& in, const StripePieces& p) const noexcept;
  bool lit_through(const LocatorInput& in, const StripePieces& p, const StripeBand& band,
                   double& centre) const noexcept;

  FeatureSettings cfg_;
  PieceFitter pieces_;
  SurfaceCheck surfaces_;
};

}  // namespace seamtrack::vision
