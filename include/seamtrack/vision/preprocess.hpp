// §4.1 on the search area: the background B (18) and the target area (19) from one
// pass over the grid lines, the seam area (31) from the grid lines' narrow peaks, and per
// band of columns the threshold T2 from a 26-level histogram (21)-(22). Reads the
// temporal minimum (20).
#pragma once

#include <cstdint>
#include <vector>

#include "seamtrack/common/image.hpp"
#include "seamtrack/vision/region_of_interest.hpp"
#include "seamtrack/vision/result.hpp"
#include "seamtrack/vision/settings.hpp"
#include "seamtrack/vision/temporal_minimum.hpp"

namespace seamtrack::vision {

class Preprocessor {
public:
  Preprocessor(const PreprocessSettings& config, int width, int height);  // allocates

  // The search area is roi, or the whole frame when roi is null. False (status
  // no_stripe and a reason in out) when nothing there is brighter than B + T1.
  bool run(const common::ImageView& f, const TemporalMinimum& previous, const RegionOfInterest* roi,
           FrameResult& out) noexcept;

  double background() const noexcept { return background_; }  // B of (18)
  const PixelBox& target_area() const noexcept { return target_; }
  // T2 of (22) for the band holding column `col`.
  float threshold(int col) const noexcept { return band_threshold_[static_cast<std::size_t>(col / cfg_.band_width)]; }

private:
  bool find_target_area(const common::ImageView& f, const TemporalMinimum& previous, const PixelBox& area,
                        bool seam_area, FrameResult& out) noexcept;
  void seam_rows(int lines, int y0, int y1) noexcept;
  void band_thresholds(const common::ImageView& f, const TemporalMinimum& previous,
                       const RegionOfInterest* roi) noexcept;

  PreprocessSettings cfg_;
  int width_, height_;

  double background_ = 0;
  PixelBox target_;
  std::vector<std::int32_t> column_peak_excess_;    // per vertical grid line: its strongest narrow peak, for (31)
  std::vector<std::int32_t> column_peak_row_;       // ... and that peak's row
  std::vector<std::uint8_t> row_max_, column_max_;  // brightest grid pixel per row / column, for (19)
  std::vector<std::int32_t> band_histogram_;        // bands x 26 levels (21)
  std::vector<float> band_threshold_;               // T2 per band (22)
};

}  // namespace seamtrack::vision
