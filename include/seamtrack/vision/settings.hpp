// The vision stage's settings: feature-extraction method, joint type and the
// thresholds of §4.1, §4.2 and §5. Keys and defaults: docs/config.md (`vision:`).
#pragma once

#include <array>
#include <initializer_list>
#include <optional>
#include <string_view>

namespace seamtrack::vision {

enum class VisionMethod { second_difference, geometric_centre, automatic };
// `automatic` (config `auto`): the classifier picks the family per frame; `none` is a
// result only (the classifier found no joint the catalogue explains).
enum class JointType { v_groove, butt, lap, fillet, multi_pass, outside_corner, bevel, automatic, none };
// How the sub-pixel centre of a column's main peak is taken (docs/vision.md).
enum class StripeCentre { centroid, crossings };

// Config spellings: "second-difference", "v-groove", "centroid", ... ("auto" for automatic).
constexpr std::string_view to_string(VisionMethod m) noexcept {
  switch (m) {
    case VisionMethod::second_difference: return "second-difference";
    case VisionMethod::geometric_centre: return "geometric-centre";
    case VisionMethod::automatic: return "auto";
  }
  return "?";
}

constexpr std::string_view to_string(JointType j) noexcept {
  switch (j) {
    case JointType::v_groove: return "v-groove";
    case JointType::butt: return "butt";
    case JointType::lap: return "lap";
    case JointType::fillet: return "fillet";
    case JointType::multi_pass: return "multi-pass";
    case JointType::outside_corner: return "outside-corner";
    case JointType::bevel: return "bevel";
    case JointType::automatic: return "auto";
    case JointType::none: return "none";
  }
  return "?";
}

constexpr std::string_view to_string(StripeCentre c) noexcept {
  switch (c) {
    case StripeCentre::centroid: return "centroid";
    case StripeCentre::crossings: return "crossings";
  }
  return "?";
}

constexpr std::optional<VisionMethod> parse_vision_method(std::string_view name) noexcept {
  for (auto m : {VisionMethod::second_difference, VisionMethod::geometric_centre, VisionMethod::automatic})
    if (to_string(m) == name) return m;
  return std::nullopt;
}

constexpr std::optional<JointType> parse_joint_type(std::string_view name) noexcept {
  for (auto j : {JointType::v_groove, JointType::butt, JointType::lap, JointType::fillet, JointType::multi_pass,
                 JointType::outside_corner, JointType::bevel, JointType::automatic})
    if (to_string(j) == name) return j;
  return std::nullopt;
}

constexpr std::optional<StripeCentre> parse_stripe_centre(std::string_view name) noexcept {
  for (auto c : {StripeCentre::centroid, StripeCentre::crossings})
    if (to_string(c) == name) return c;
  return std::nullopt;
}

struct PreprocessSettings {
  int grid_step = 10;          // spacing of the grid lines of (18)-(19), px
  double t1 = 25;              // T1 of (19): grey levels above the background B
  bool temporal_min = true;    // (20): min with the previous frame against arc and spatter
  bool arc_light = false;      // welding light expected: a frame without (20) is not ok
  int band_width = 16;         // columns per sub-area of the histograms (21)
  double s1_per_column = 2.0;  // S1 of (22), pixels per column of the band
  double s2_per_column = 1.0;  // S2 of (22), pixels per column of the band
  double smooth_sigma = 1.2;   // Gaussian filter along each column profile, px
  bool seam_area = true;       // restrict rows by the row-intensity peak (31)
  int groove_height_px = 160;  // h_w of (31)
  int margin_px = 24;          // m_w of (31)
};

struct StripeSettings {
  StripeCentre centre = StripeCentre::centroid;
  double centroid_level = 0.3;  // centroid over the peak above B + level (peak - B)
  double crossing_level = 0.5;  // crossings of B + level (peak - B)
  double skew = 1.0;            // the sensor's profile width below / above the peak (+v / -v side)
  int max_width_px = 60;        // a wider peak is glare, not the stripe
  int neighbour_window = 3;     // columns each side for the neighbour criterion
  double neighbour_max_jump_px = 3.0;
  int max_interpolation_gap_px = 6;  // longer gaps stay gaps (a butt joint's gap)
  double min_valid_fraction = 0.25;  // of the target-area width, else "no stripe"
  int min_valid_columns = 40;
  bool steger = true;  // Steger ridge where the stripe is wide or steep
  double steger_wide_px = 9.0;
  double steger_steep_slope = 0.8;  // |dv/du| above this
};

struct RoiSettings {
  bool enabled = true;
  int margin_rows = 24;
  int margin_cols = 24;
};

struct FeatureSettings {
  double hough_slope_max = 0.6;  // |p| range of (28) after the Hotelling transform
  int hough_slope_steps = 49;
  double hough_bin_px = 1.0;
  double main_line_tolerance_px = 2.0;
  int d2_step_px = 6;            // arm of the second difference, in points
  double d2_min_px = 0.8;        // smallest second difference taken as a turning point
  double d2_noise_factor = 6.0;  // ... and at least this many noise sigmas (MAD) of d2
  int corner_exclusion_px = 4;   // points next to a corner left out of line fits
  int min_segment_points = 8;
  int ransac_iterations = 64;
  double ransac_inlier_px = 0.8;
  double border_px = 5.0;  // §5.2: border where the profile is this close to the main vector
  int hanning_window = 9;
  int min_gap_px = 3;           // butt: a stripe break at least this wide
  int max_gap_px = 0;           // butt: a wider break is missing stripe, not a gap (0: no limit)
  bool lap_square_edge = true;  // lap: the upper plate's edge is cut square (a hidden corner is inferred)
  std::optional<std::array<double, 2>> desired_uv;  // §6.3: pick the candidate nearest this
};

struct GatingSettings {
  bool enabled = true;
  double max_jump_px = 12.0;  // seam point further than this from the track is rejected
  int reacquire_frames = 5;   // after this many rejections in a row the track restarts
};

struct VisionSettings {
  VisionMethod method = VisionMethod::automatic;
  JointType joint = JointType::v_groove;
  PreprocessSettings preprocess{};
  StripeSettings stripe{};
  RoiSettings roi{};
  FeatureSettings features{};
  GatingSettings gating{};
  // A seam point whose confidence is below this is refused (docs/vision.md "Validity").
  double min_confidence = 0.2;
};

}  // namespace seamtrack::vision
