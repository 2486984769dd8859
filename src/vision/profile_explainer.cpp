#include "seamtrack/vision/profile_explainer.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "seamtrack/vision/line_fit.hpp"

namespace seamtrack::vision {

namespace {
// A point is explained within this many RANSAC inlier widths of its piece's line: a
// speckled stripe's centres scatter by about one, a reflection or glare fragment lies
// many away.
constexpr double kExplainedInliers = 3.0;
constexpr int kMaxBreaks = kMaxExplainedPieces - 1;
}  // namespace

ProfileExplainer::ProfileExplainer(const FeatureSettings& config, int width) : cfg_(config) {
  inliers_.assign(static_cast<std::size_t>(width), 0);
}

Explanation ProfileExplainer::explain(const Polyline& measured, const double* breaks_u, int count,
                                      double window) noexcept {
  if (count <= 0) return {};
  return run(measured, breaks_u, count, breaks_u[0] - window, std::nan(""), window);
}

Explanation ProfileExplainer::explain_between(const Polyline& measured, const double* breaks_u, int count, double lo_u,
                                              double hi_u) noexcept {
  return run(measured, breaks_u, count, lo_u, hi_u, 0);
}

Explanation ProfileExplainer::run(const Polyline& measured, const double* breaks_u, int count, double lo_u, double hi_u,
                                  double window) noexcept {
  Explanation ex;
  if (count <= 0 || measured.size == 0) return ex;
  const double excl = cfg_.corner_exclusion_px;
  double b[kMaxBreaks + 2];
  int n = 0;
  b[n++] = lo_u;
  for (int i = 0; i < count && n < kMaxBreaks + 1; ++i)
    if (breaks_u[i] > b[n - 1] + 2 * excl) b[n++] = breaks_u[i];
  b[n] = std::isnan(hi_u) ? b[n - 1] + window : hi_u;
  const double* u = measured.u.data();
  const double* v = measured.v.data();
  const double* e = u + measured.size;
  const double tol = kExplainedInliers * cfg_.ransac_inlier_px;
  int explained = 0;
  bool first = false, last = false;
  for (int s = 0; s < n; ++s) {
    const auto i0 = static_cast<std::size_t>(std::upper_bound(u, e, b[s] + (s == 0 ? 0 : excl)) - u);
    const auto i1 = static_cast<std::size_t>(std::lower_bound(u, e, b[s + 1] - (s + 1 == n ? 0 : excl)) - u);
    if (i1 <= i0 || static_cast<int>(i1 - i0) < cfg_.min_segment_points) continue;
    const std::size_t m = i1 - i0;
    const auto line =
        ransac_line({u + i0, m}, {v + i0, m}, cfg_.ransac_inlier_px, cfg_.ransac_iterations, {inliers_.data(), m});
    if (!line) continue;
    ++ex.pieces;
    if (s == 0) first = true, ex.first = *line;
    if (s + 1 == n) last = true, ex.last = *line;
    ex.points += static_cast<int>(m);
    int in_piece = 0;
    for (std::size_t k = i0; k < i1; ++k) in_piece += std::abs(line->distance({u[k], v[k]})) <= tol;
    explained += in_piece;
    const double share = static_cast<double>(in_piece) / static_cast<double>(m);
    if (s == 0) ex.first_fraction = share;
    if (s + 1 == n) ex.last_fraction = share;
  }
  ex.both_sides = first && last;
  ex.fraction = ex.points > 0 ? static_cast<double>(explained) / ex.points : 0.0;
  return ex;
}

int feature_breaks(const FrameResult& r, double* out) noexcept {
  int n = 0;
  for (std::size_t i = 0; i < r.feature_count; ++i) out[n++] = r.features[i].uv.x();
  if (n == 0) out[n++] = r.seam.uv.x();
  // Insertion sort: at most kMaxFeatures values.
  for (int i = 1; i < n; ++i)
    for (int k = i; k > 0 && out[k - 1] > out[k]; --k) std::swap(out[k - 1], out[k]);
  return n;
}

}  // namespace seamtrack::vision
