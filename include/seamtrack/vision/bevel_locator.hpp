// Single-bevel (half-V) joints: one plate bevelled, the other square. The square face
// shows as a jump in the stripe right beside the groove's root (the face hidden) or
// as a steep wall. BevelLocator reads the bevel beside the root turning point: the
// plate beyond the jump and the plate on the bevel's side are RANSAC fits; the bevel
// runs from the root to its first point back on its plate. The root: the bevel's end
// (where the stripe leaves the bevel line) and the square face at that depth, the
// face being the normal of the square plate through its top edge (3-D, laser plane);
// the seam point is their midpoint (the bevel line meets the face when closed).
#pragma once

#include <cstdint>
#include <vector>

#include "seamtrack/vision/corner_candidates.hpp"
#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

class BevelLocator final : public JointLocator {
public:
  BevelLocator(const VisionSettings& config, int width);  // allocates
  bool locate(const LocatorInput& in, FrameResult& out) noexcept override;
  // The single bevel beside the root turning point rc; false with nothing added and
  // the reason in `why` when there is none. hidden_face_only: only a square face seen
  // as a jump or a hole (a V-groove's or U-groove's wall is seen).
  bool read(const LocatorInput& in, const CornerCandidate& rc, FrameResult& out, const char*& why,
            bool hidden_face_only = false) noexcept;

private:
  FeatureSettings cfg_;
  std::vector<std::uint8_t> inliers_;  // RANSAC's, for the lines
};

}  // namespace seamtrack::vision
