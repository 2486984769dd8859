// The stripe's centre per column (§5.1.2 plus sub-pixel) in the target area: each
// column's main peak (stripe.hpp), the neighbour criterion and the chain filter, a
// second look into holes left by rejected glints, Steger's ridge point where the
// stripe is wide or steep, interpolation of short gaps; then the point arrays the
// feature methods work on.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "seamtrack/common/image.hpp"
#include "seamtrack/vision/preprocess.hpp"
#include "seamtrack/vision/region_of_interest.hpp"
#include "seamtrack/vision/result.hpp"
#include "seamtrack/vision/settings.hpp"
#include "seamtrack/vision/temporal_minimum.hpp"

namespace seamtrack::vision {

// Points ordered along u, at most one per column; capacity fixed at construction.
struct Polyline {
  std::vector<double> u, v;
  std::size_t size = 0;
  std::span<const double> us() const noexcept { return {u.data(), size}; }
  std::span<const double> vs() const noexcept { return {v.data(), size}; }
};

struct StripePoints {
  Polyline measured;  // measured centres: what the line fits use
  Polyline middle;    // measured and interpolated columns: the column, the binary stripe's middle (§4.2)
  Polyline centre;    // the same columns: the sub-pixel centre (§5)
};

class CentreLineExtractor {
public:
  CentreLineExtractor(const VisionSettings& config, int width, int height);  // allocates

  // Fills out.centre over the target area (rows of the ROI when roi is set) and
  // points(). False (status no_stripe and a reason in out) with too few stripe columns.
  bool run(const common::ImageView& f, const TemporalMinimum& previous, const Preprocessor& area,
           const RegionOfInterest* roi, FrameResult& out) noexcept;
  const StripePoints& points() const noexcept { return points_; }

private:
  struct Source {  // what a column is measured on
    const common::ImageView& frame;
    const TemporalMinimum& previous;
    const Preprocessor& area;
  };
  bool measure_column(const Source& s, int col, int lo, int hi, float near, CentreLine& cl) noexcept;
  void refill_holes(const Source& s, CentreLine& cl) noexcept;
  bool bridge(const Source& s, int a, int b, float va, float vb, CentreLine& cl) noexcept;
  void reject_glare_cuts(CentreLine& cl) noexcept;
  void steger_refine(const common::ImageView& f, CentreLine& cl) const noexcept;
  void steep_refine(const Source& s, CentreLine& cl) noexcept;
  void fill_points(const CentreLine& cl) noexcept;

  StripeSettings cfg_;
  int min_chain_points_, chain_bridge_gap_;  // chain_filter's min_points and bridge_gap
  int width_, height_;

  std::vector<std::uint8_t> column_minimum_, column_current_;  // one column: (20), the current frame
  std::vector<float> smoothed_;                                // find_column_peak's scratch
  std::vector<float> cuts_;                                    // reject_glare_cuts: the measured columns' cuts
  std::vector<std::uint8_t> glare_;                            // reject_glare_cuts: per column, a glare cut
  float taps_[31] = {};                                        // the Gaussian along a column
  int radius_ = 0;

  StripePoints points_;

  // steep_refine: the row cuts around one column.
  static constexpr int kMaxRowCuts = 32;
  double row_u_[kMaxRowCuts] = {}, row_v_[kMaxRowCuts] = {};

  // refill_holes: a hole's columns, kept while the stripe is sought under them.
  static constexpr int kMaxHole = 64;      // columns
  static constexpr int kIslandFactor = 2;  // a chain shorter than this x min_segment_points is an island
  float saved_v_[kMaxHole] = {}, saved_u_[kMaxHole] = {}, saved_upper_[kMaxHole] = {}, saved_lower_[kMaxHole] = {},
        saved_amplitude_[kMaxHole] = {};
  CentreState saved_state_[kMaxHole] = {};
};

}  // namespace seamtrack::vision
