// How much of the stripe around a joint's features its straight pieces explain: the
// measured centres split at the features, one line per piece, the share of points
// within a few inlier widths of their piece's line. The validator's continuity check
// and the classifier's score (docs/vision.md "Validity").
#pragma once

#include <cstdint>
#include <vector>

#include "seamtrack/vision/centre_line.hpp"
#include "seamtrack/vision/line_fit.hpp"
#include "seamtrack/vision/result.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

inline constexpr int kMaxExplainedPieces = 9;

struct Explanation {
  double fraction = 0;                           // explained points / points counted (0 when none counted)
  int points = 0;                                // points counted: in pieces long enough to fit, off the breaks
  int pieces = 0;                                // pieces fitted
  bool both_sides = false;                       // the pieces before the first break and after the last were fitted
  Line2 first{}, last{};                         // their lines (valid when both_sides)
  double first_fraction = 0, last_fraction = 0;  // the share each explains
};

// The features' u, ascending (the seam point's when there is no feature): the breaks for
// explain(). `out` holds kMaxFeatures + 1; returns the count.
int feature_breaks(const FrameResult& result, double* out) noexcept;

class ProfileExplainer {
public:
  ProfileExplainer(const FeatureSettings& config, int width);  // allocates

  // breaks_u: the features' u, ascending (closer ones are merged); the pieces run from
  // window px before the first to window px after the last.
  Explanation explain(const Polyline& measured, const double* breaks_u, int count, double window) noexcept;
  // The same with the pieces running from lo_u to hi_u (the classifier compares every
  // family's reading over one stretch of stripe).
  Explanation explain_between(const Polyline& measured, const double* breaks_u, int count, double lo_u,
                              double hi_u) noexcept;

private:
  // hi_u NaN: window px after the last break kept.
  Explanation run(const Polyline& measured, const double* breaks_u, int count, double lo_u, double hi_u,
                  double window) noexcept;

  FeatureSettings cfg_;
  std::vector<std::uint8_t> inliers_;  // RANSAC's
};

}  // namespace seamtrack::vision
