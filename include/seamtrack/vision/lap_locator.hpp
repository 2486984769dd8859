// Lap joint: two parallel surfaces one step apart, the upper plate on either side. The
// step is found, in the order tried, as a break in the stripe (a hole or a jump: the
// step face unseen), a pair of opposite turning points (the face seen) or a small step
// between nearly parallel lines (a thin sheet). The upper plate is the piece on the
// camera's side of the other; its edge ends the upper piece. The root, the inner
// corner: the face's line (read row by row) on the lower plate where light is found on
// the face; else from the edge and the view: the edge's foot on the lower plate where
// the lines pin it within a pixel or the edge is declared square
// (features.lap_square_edge), else refused. Refused besides: plates far from parallel,
// an edge too far along the plate for a step face, a stripe that steps back to the
// lower surface beyond the upper piece (a raised block has two steps), a root off the
// stripe.
#pragma once

#include <array>
#include <cstdint>

#include "seamtrack/vision/joint_checks.hpp"
#include "seamtrack/vision/joint_locator.hpp"
#include "seamtrack/vision/settings.hpp"
#include "seamtrack/vision/stripe_pieces.hpp"

namespace seamtrack::vision {

class LapLocator final : public JointLocator {
public:
  LapLocator(const VisionSettings& config, int width);  // allocates
  bool locate(const LocatorInput& in, FrameResult& out) noexcept override;

private:
  bool find_face(const CornerCandidates& cs, const Polyline& measured, int& left_end, int& right_start) const noexcept;
  bool find_step(const Polyline& measured, int& left_end, int& right_start) const noexcept;
  bool read(const LocatorInput& in, int left_end, int right_start, bool step_only, FrameResult& out) noexcept;
  bool face_corners(const StripePieces& p, const Line2& face, int up, geometry::Vec2& root,
                    geometry::Vec2& edge) const noexcept;
  geometry::Vec2 stripe_end(const LocatorInput& in, const Line2& line, const geometry::Vec2& from,
                            int dir) const noexcept;
  bool face_rows(const LocatorInput& in, const StripePieces& p, int up, Line2& face) noexcept;
  double stripe_fwhm(const LocatorInput& in, const Line2& lower, const geometry::Vec2& start, int away) const noexcept;
  bool hidden_root(const LocatorInput& in, const StripePieces& p, int up, bool step_only, geometry::Vec2& root,
                   FrameResult& out) const noexcept;

  FeatureSettings cfg_;
  double min_jump_px_;  // a jump without a hole that find_break takes as the break
  PieceFitter pieces_;
  SurfaceCheck surfaces_;
  static constexpr std::size_t kMaxFaceRows = 256;
  std::array<double, kMaxFaceRows> face_x_{}, face_y_{};  // face_rows: the rows' centres
  std::array<std::uint8_t, kMaxFaceRows> face_in_{};      // ... RANSAC's inliers
  double fwhm_ = 0;                                       // the stripe's, across the lower plate (read)
};

}  // namespace seamtrack::vision
