// Stripe centre per column (§5.1.2 plus sub-pixel): main peak by area above
// the adaptive threshold, Gaussian smoothing around it, grey-level centroid or
// the skew-corrected chord of the level crossings,
// the binary stripe's upper and lower edges (§4.2), then the neighbour
// criterion and linear interpolation of short gaps.
#pragma once

#include <cstdint>
#include <span>

#include "seamtrack/vision/result.hpp"

namespace seamtrack::vision {

struct ColumnPeak {
  bool found = false;
  bool too_wide = false;       // the main peak is wider than max_width (glare)
  float centre = 0;            // sub-pixel centre, in window rows
  float upper = 0, lower = 0;  // threshold crossings of the smoothed profile
  float amplitude = 0;         // smoothed peak minus background
  int width = 0;               // pixels above the threshold in the main peak
};

// Normalised Gaussian taps, radius ceil(3 sigma) (at most 15): returns the radius.
int gaussian_kernel(double sigma, std::span<float> taps) noexcept;

// One column profile (rows of the search window). The main peak is chosen on
// `col` (the temporal minimum (20), steady against arc and spatter); the centre
// and edges are measured on `measure` (the current frame: the minimum of a moving
// stripe lags by half its motion). Pass the same column twice without (20).
// scratch holds at least col.size() floats.
// centroid: grey-level centroid above B + level (peak - B): the profile's mean,
// pulled towards a skewed tail. crossings: the crossings x0 < x1 of B + level
// (peak - B) and the centre x0 + (x1 - x0) / (1 + skew), skew = the profile's
// width on the +v side over the -v side: the mode of a split Gaussian at any
// level, saturated flat top or not (skew 1: the chord's midpoint).
enum class CentreMode { centroid, crossings };
ColumnPeak find_column_peak(std::span<const std::uint8_t> col, std::span<const std::uint8_t> measure, float threshold,
                            float background, float level, int max_width, std::span<const float> taps, int radius,
                            std::span<float> scratch, CentreMode mode = CentreMode::centroid,
                            float skew = 1.0f) noexcept;

// The stripe's skew (width on the +v side over the -v side) at one column profile,
// no ground truth: smoothed with taps, the main peak within 2 rows of `near` (the
// extractor's centre), its crossings x0 < x1 of B + hi_level (peak - B) and of
// B + lo_level (peak - B), skew = (x1(lo) - x1(hi)) / (x0(hi) - x0(lo)): a split
// Gaussian's sigma ratio, saturated or not, while both levels lie on the flanks.
// False when a flank leaves the profile. scratch holds col.size() floats.
bool column_skew(std::span<const std::uint8_t> col, int near, float background, float hi_level, float lo_level,
                 std::span<const float> taps, int radius, std::span<float> scratch, float& skew) noexcept;

// Rejects measured points that disagree with the median of their measured
// neighbours (within `window` columns each side) by more than max_jump.
void neighbour_criterion(CentreLine& line, int window, double max_jump) noexcept;

// Links measured points column to column (at most 2 columns missing, v within
// max_jump per column of the chain's running slope, plus half the column cut) and rejects the chains shorter
// than max(min_points, min_fraction x the longest): spatter streaks, glints, the
// rim of arc glow, against the long pieces of the stripe. With bridge_gap > 0 a short
// chain (still >= min_points) is kept where it continues a long chain's height across
// a gap of at most bridge_gap columns (a plate piece cut off by dim columns).
void chain_filter(CentreLine& line, double max_jump, int min_points, double min_fraction, int bridge_gap = 0) noexcept;

// The chain chain_filter links from measured column c on: its point count, and its
// last column in end.
int chain_from(const CentreLine& line, int c, double max_jump, int& end) noexcept;

// Fills gaps of at most max_gap columns between measured points linearly.
void interpolate_gaps(CentreLine& line, int max_gap) noexcept;

}  // namespace seamtrack::vision

namespace seamtrack::vision {

// Steger's ridge point near pixel (row, col) of an 8-bit image: Gaussian
// derivatives at scale sigma, the Hessian's strongest (negative) curvature
// direction n, and the sub-pixel offset t = -(n . grad) / (n^T H n) along it.
// Moves to the neighbouring pixel up to twice when |t n| leaves the pixel.
// Returns false when there is no bright ridge there.
struct RidgePoint {
  double u = 0, v = 0;
  double strength = 0;  // -lambda, grey levels per px^2
};
bool steger_point(const std::uint8_t* data, std::size_t stride, int width, int height, int row, int col, double sigma,
                  RidgePoint& out) noexcept;

}  // namespace seamtrack::vision
