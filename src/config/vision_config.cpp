#include "seamtrack/config/vision_config.hpp"

#include <string>

#include "keys.hpp"

namespace seamtrack::config {

namespace {

using Vis = vision::VisionSettings;
using Pre = vision::PreprocessSettings;
using Stripe = vision::StripeSettings;
using Roi = vision::RoiSettings;
using Feat = vision::FeatureSettings;
using Gate = vision::GatingSettings;

// In this section a key without a value (`t1:`) keeps its default.
auto int_in(int lo, int hi) { return unless_null(integer_in(lo, hi)); }
auto num_in(double lo, double hi) { return unless_null(number_in(lo, hi)); }

Section<Vis> make_vision_section() {
  Section<Vis> table{"vision", {}, {}};
  table.keys = {
      field("method", at<&Vis::method>(),
            named(vision::parse_vision_method, "expected second-difference, geometric-centre or auto"), "auto"),
      field("joint", at<&Vis::joint>(),
            named(vision::parse_joint_type,
                  "expected v-groove, butt, lap, fillet, multi-pass, outside-corner, bevel or auto"),
            "v-groove"),
      field("min_confidence", at<&Vis::min_confidence>(), num_in(0, 1), "0.2"),
      field("preprocess.grid_step", at<&Vis::preprocess, &Pre::grid_step>(), int_in(2, 64), "10"),
      field("preprocess.t1", at<&Vis::preprocess, &Pre::t1>(), num_in(1, 254), "25"),
      field("preprocess.temporal_min", at<&Vis::preprocess, &Pre::temporal_min>(), boolean(), "true"),
      checked(field("preprocess.arc_light", at<&Vis::preprocess, &Pre::arc_light>(), boolean(), "false"),
              [](const Node& map, const Vis& v) {
                if (v.preprocess.arc_light && !v.preprocess.temporal_min)
                  map.at("arc_light").fail("needs temporal_min: true (the minimum vets the frames)");
              }),
      field("preprocess.band_width", at<&Vis::preprocess, &Pre::band_width>(), int_in(2, 256), "16"),
      field("preprocess.s1_per_column", at<&Vis::preprocess, &Pre::s1_per_column>(), num_in(0.1, 100), "2"),
      field("preprocess.s2_per_column", at<&Vis::preprocess, &Pre::s2_per_column>(), num_in(0.1, 100), "1"),
      field("preprocess.smooth_sigma", at<&Vis::preprocess, &Pre::smooth_sigma>(), num_in(0.3, 5), "1.2"),
      field("preprocess.seam_area", at<&Vis::preprocess, &Pre::seam_area>(), boolean(), "true"),
      field("preprocess.groove_height_px", at<&Vis::preprocess, &Pre::groove_height_px>(), int_in(0, 16384), "160"),
      field("preprocess.margin_px", at<&Vis::preprocess, &Pre::margin_px>(), int_in(0, 16384), "24"),
      field("stripe.centre", at<&Vis::stripe, &Stripe::centre>(),
            named(vision::parse_stripe_centre, "expected centroid or crossings"), "centroid"),
      field("stripe.centroid_level", at<&Vis::stripe, &Stripe::centroid_level>(), num_in(0.05, 0.95), "0.3"),
      field("stripe.crossing_level", at<&Vis::stripe, &Stripe::crossing_level>(), num_in(0.1, 0.95), "0.5"),
      field("stripe.skew", at<&Vis::stripe, &Stripe::skew>(), num_in(0.2, 5), "1.0"),
      field("stripe.max_width_px", at<&Vis::stripe, &Stripe::max_width_px>(), int_in(2, 1000), "60"),
      field("stripe.neighbour_window", at<&Vis::stripe, &Stripe::neighbour_window>(), int_in(1, 32), "3"),
      field("stripe.neighbour_max_jump_px", at<&Vis::stripe, &Stripe::neighbour_max_jump_px>(), num_in(0.1, 1000),
            "3.0"),
      field("stripe.max_interpolation_gap_px", at<&Vis::stripe, &Stripe::max_interpolation_gap_px>(), int_in(0, 1000),
            "6"),
      field("stripe.min_valid_fraction", at<&Vis::stripe, &Stripe::min_valid_fraction>(), num_in(0, 1), "0.25"),
      field("stripe.min_valid_columns", at<&Vis::stripe, &Stripe::min_valid_columns>(), int_in(3, 16384), "40"),
      field("stripe.steger", at<&Vis::stripe, &Stripe::steger>(), boolean(), "true"),
      field("stripe.steger_wide_px", at<&Vis::stripe, &Stripe::steger_wide_px>(), num_in(1, 1000), "9"),
      field("stripe.steger_steep_slope", at<&Vis::stripe, &Stripe::steger_steep_slope>(), num_in(0.01, 100), "0.8"),
      field("roi.enabled", at<&Vis::roi, &Roi::enabled>(), boolean(), "true"),
      field("roi.margin_rows", at<&Vis::roi, &Roi::margin_rows>(), int_in(1, 16384), "24"),
      field("roi.margin_cols", at<&Vis::roi, &Roi::margin_cols>(), int_in(0, 16384), "24"),
      field("features.hough_slope_max", at<&Vis::features, &Feat::hough_slope_max>(), num_in(0.01, 10), "0.6"),
      field("features.hough_slope_steps", at<&Vis::features, &Feat::hough_slope_steps>(), int_in(3, 2001), "49"),
      field("features.hough_bin_px", at<&Vis::features, &Feat::hough_bin_px>(), num_in(0.1, 50), "1.0"),
      field("features.main_line_tolerance_px", at<&Vis::features, &Feat::main_line_tolerance_px>(), num_in(0.1, 100),
            "2.0"),
      field("features.d2_step_px", at<&Vis::features, &Feat::d2_step_px>(), int_in(1, 100), "6"),
      field("features.d2_min_px", at<&Vis::features, &Feat::d2_min_px>(), num_in(0.01, 1000), "0.8"),
      field("features.d2_noise_factor", at<&Vis::features, &Feat::d2_noise_factor>(), num_in(0, 1000), "6"),
      field("features.corner_exclusion_px", at<&Vis::features, &Feat::corner_exclusion_px>(), int_in(0, 200), "4"),
      field("features.min_segment_points", at<&Vis::features, &Feat::min_segment_points>(), int_in(2, 10000), "8"),
      field("features.ransac_iterations", at<&Vis::features, &Feat::ransac_iterations>(), int_in(1, 10000), "64"),
      field("features.ransac_inlier_px", at<&Vis::features, &Feat::ransac_inlier_px>(), num_in(0.01, 100), "0.8"),
      field("features.lap_square_edge", at<&Vis::features, &Feat::lap_square_edge>(), boolean(), "true"),
      field("features.border_px", at<&Vis::features, &Feat::border_px>(), num_in(0.1, 1000), "5.0"),
      checked(field("features.hanning_window", at<&Vis::features, &Feat::hanning_window>(), int_in(1, 101), "9"),
              [](const Node& map, const Vis& v) {
                if (v.features.hanning_window % 2 == 0) map.at("hanning_window").fail("must be odd (a centred window)");
              }),
      field("features.min_gap_px", at<&Vis::features, &Feat::min_gap_px>(), int_in(1, 10000), "3"),
      field("features.max_gap_px", at<&Vis::features, &Feat::max_gap_px>(), int_in(0, 100000), "0"),
      field("features.desired_uv", at<&Vis::features, &Feat::desired_uv>(),
            unless_null([](const Node& n, std::optional<std::array<double, 2>>& uv) {
              n.expect_sequence(2);
              uv = std::array<double, 2>{n[0].as<double>(), n[1].as<double>()};
            }),
            "none"),
      field("gating.enabled", at<&Vis::gating, &Gate::enabled>(), boolean(), "true"),
      field("gating.max_jump_px", at<&Vis::gating, &Gate::max_jump_px>(), num_in(0.1, 100000), "12"),
      field("gating.reacquire_frames", at<&Vis::gating, &Gate::reacquire_frames>(), int_in(1, 100000), "5"),
  };
  return table;
}

}  // namespace

const Section<Vis>& vision_section() {
  static const Section<Vis> s = make_vision_section();
  return s;
}

Vis parse_vision(const Node& node) { return read_section(vision_section(), node); }

template void parse_section(const Section<Vis>&, const Node&, Vis&, Notes&);

}  // namespace seamtrack::config
