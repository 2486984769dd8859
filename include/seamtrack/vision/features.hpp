// The two feature methods on the stripe's centre/middle line, as arrays of
// points ordered along u. All outputs go into caller-owned spans.
#pragma once

#include <cstdint>
#include <span>

#include "seamtrack/vision/line_fit.hpp"

namespace seamtrack::vision {

// Hotelling transform (23)-(25): mean and the eigenvector matrix V (rows: major
// axis first, oriented towards +u). h = V (m - mean).
struct Hotelling {
  geometry::Vec2 mean = geometry::Vec2::Zero();
  geometry::Mat2 v = geometry::Mat2::Identity();
  geometry::Vec2 forward(const geometry::Vec2& p) const noexcept { return v * (p - mean); }
  geometry::Vec2 inverse(const geometry::Vec2& h) const noexcept { return v.transpose() * h + mean; }  // (30)
};
Hotelling hotelling(std::span<const double> x, std::span<const double> y) noexcept;

// Takagi-Sugeno filter (26) with the membership (27) over +-5 points; x is kept.
void ts_fuzzy_filter(std::span<const double> y, std::span<double> out) noexcept;

// Hanning filter of odd length `window` (§5.2).
void hanning_filter(std::span<const double> y, int window, std::span<double> out) noexcept;

// Second difference d2[k] = y[k+s] - 2 y[k] + y[k-s] (0 within s of the ends).
void second_difference(std::span<const double> y, int step, std::span<double> out) noexcept;

// Indices of local maxima of |d2| at least min_abs, at least `step` apart,
// strongest first kept on conflict; returns how many were written (ascending index).
std::size_t turning_points(std::span<const double> d2, int step, double min_abs, std::span<int> out) noexcept;

// §5.2 on a profile given as deviation e(i) = y_p(i) - y_v(i) from the main vector.
struct GrooveShape {
  bool found = false;
  int bottom = 0;         // template-matching peak
  double b1 = 0, b2 = 0;  // sub-pixel border indices where |e| falls below border_px
  double fu = 0, fv = 0;  // gravity centre (32), in index / y units
};
// xs/yp/yv: index positions, profile and main-vector y; e = yp - yv.
GrooveShape geometric_centre(std::span<const double> xs, std::span<const double> yp, std::span<const double> yv,
                             double border_px, int template_half_width) noexcept;

}  // namespace seamtrack::vision
