// What the extractor reports for one frame: a fixed-capacity struct that the
// pipeline fills without allocating (buffers are sized once, by Pipeline).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "seamtrack/vision/line_fit.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::vision {

enum class FeatureName : std::uint8_t { left_edge, right_edge, root, edge, centre };
std::string_view to_string(FeatureName n) noexcept;

enum class Status : std::uint8_t {
  ok,
  bad_frame,    // wrong size or type
  no_stripe,    // nothing brighter than background + T1, or too few stripe columns
  no_features,  // a stripe, but not the configured joint
  gated,        // features found but rejected as a gross error against the track
  unvetted,     // arc light and no temporal minimum (20) yet (first frame after reset): no feature
  triangulation_failed,
};
std::string_view to_string(Status s) noexcept;

struct Feature {
  FeatureName name = FeatureName::root;
  geometry::Vec2 uv = geometry::Vec2::Zero();   // OpenCV pixel convention
  geometry::Vec3 xyz = geometry::Vec3::Zero();  // camera frame, mm, through the laser plane
  double confidence = 0;                        // [0, 1]
};

inline constexpr std::size_t kMaxFeatures = 4;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Per-column sub-pixel centre of the stripe (index = column).
enum class CentreState : std::uint8_t { none, measured, interpolated, rejected };
struct CentreLine {
  std::vector<float> u;          // sub-pixel u (the column, or Steger's ridge point)
  std::vector<float> v;          // sub-pixel v
  std::vector<float> amplitude;  // smoothed peak above background, grey levels
  std::vector<float> upper;      // §4.2 upper / lower edge of the binary stripe
  std::vector<float> lower;
  std::vector<CentreState> state;
  int first = 0, last = -1;  // columns searched this frame
  void resize(int width);    // at construction only
};

struct FrameResult {
  Status status = Status::no_stripe;
  const char* reason = "";                                // a literal; empty when ok
  VisionMethod method = VisionMethod::second_difference;  // the method that produced the features
  JointType joint = JointType::v_groove;                  // the family read (auto: the classifier's pick, or none)
  std::array<Feature, kMaxFeatures> features{};
  std::size_t feature_count = 0;
  Feature seam{};  // the point to track
  // Root opening, groove top width, high-low (lap: step), cross-section (docs/vision.md).
  double gap_mm = kNaN, width_mm = kNaN, mismatch_mm = kNaN, area_mm2 = kNaN;
  Line2 main_line{};  // image coordinates
  bool has_main_line = false;
  bool roi_used = false;      // searched only the tracked region of interest
  bool roi_fallback = false;  // the ROI lost the stripe and the full frame was searched
  int search_x0 = 0, search_y0 = 0, search_x1 = 0, search_y1 = 0;  // target area (19)/(31)
  double background = 0;                                           // B of (18)
  double gate_jump_px = 0;                                         // distance from the track when gated
  double time_us = 0;
  // preprocessing (18)-(22)/(31), column centres (§5.1.2, Steger), features + 3-D, in µs.
  std::array<double, 3> stage_us{};
  CentreLine centre;

  bool ok() const noexcept { return status == Status::ok; }
  const Feature* find(FeatureName n) const noexcept;
};

}  // namespace seamtrack::vision
