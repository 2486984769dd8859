#include "seamtrack/vision/stripe_pieces.hpp"

#include <algorithm>
#include <cmath>

#include "seamtrack/vision/corner_fit.hpp"
#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/median.hpp"
#include "seamtrack/vision/pipeline.hpp"

namespace seamtrack::vision {

using geometry::Vec2;

namespace {

// How far piece_end follows a lit line past the last measured centre (centres the
// chain filter dropped next to glare), columns or rows.
constexpr int kMaxEndWalk = 64;

// From index `from` outwards (dir -1: towards lower indices), the first centre that
// starts a run of kInnerRun centres on `line`, within [lo, hi]: where a piece really
// ends when the centres next to the break lie on something else (a lit gap bottom).
constexpr int kInnerRun = 3;
int inner_end(const Polyline& m, const Line2& line, int from, int dir, int lo, int hi, double tol) noexcept {
  auto on = [&](int i) { return std::abs(line.distance({m.u[uz(i)], m.v[uz(i)]})) <= tol; };
  for (int i = from; i >= lo && i <= hi; i += dir) {
    const int last = i + dir * (kInnerRun - 1);
    if (last < lo || last > hi) break;
    bool run = true;
    for (int k = 0; k < kInnerRun && run; ++k) run = on(i + dir * k);
    if (run) return i;
  }
  return from;
}

}  // namespace

Vec2 piece_end(const common::ImageView& f, const Line2& line, const Vec2& from, int dir, double background) noexcept {
  // A steep line is walked row by row and sampled across along the row.
  const bool steep = std::abs(line.dir.y()) > std::abs(line.dir.x());
  const int step = steep ? (line.dir.y() > 0 ? dir : -dir) : dir;
  auto at = [&](double k) {
    return steep ? Vec2(line.point.x() + (k - line.point.y()) * line.dir.x() / line.dir.y(), k) : on_line(line, k);
  };
  auto amp = [&](int k) {
    if (k < 0 || k >= (steep ? f.height : f.width)) return 0.0;
    const Vec2 p = at(k);
    const int a0 = static_cast<int>(std::lround(steep ? p.x() : p.y())), lim = (steep ? f.width : f.height) - 1;
    double best = 0;
    for (int a = std::max(0, a0 - 2); a <= std::min(lim, a0 + 2); ++a)  // the current frame: (20) erodes a moving end
      best = std::max(best, (steep ? f.at(k, a) : f.at(a, k)) - background);
    return best;
  };
  const int start = static_cast<int>(steep ? from.y() : from.x());
  double ref[9];
  int n = 0;
  for (int j = 1; j <= 9; ++j) ref[n++] = amp(start - step * j);
  const double half = 0.5 * median_in_place(ref, n);
  double prev = amp(start);
  int k = start;
  if (prev < half) {  // the last measured centre is already dim: look back
    while (std::abs(k - start) < 8 && amp(k - step) < half) k -= step;
    prev = amp(k - step);
    k -= step;
  }
  for (int j = 0; j < kMaxEndWalk; ++j) {
    const double next = amp(k + step);
    if (next < half) return at(k + step * (prev - half) / std::max(1e-9, prev - next));
    prev = next;
    k += step;
  }
  return at(k);
}

bool find_break(const Polyline& measured, const FeatureSettings& config, double min_jump_px, int& left_end,
                int& right_start) noexcept {
  const double* u = measured.u.data();
  const double* v = measured.v.data();
  const std::size_t n = measured.size;
  double best = 0;
  left_end = right_start = -1;
  for (std::size_t i = 1; i < n; ++i) {
    const double du = u[i] - u[i - 1], dv = std::abs(v[i] - v[i - 1]);
    // A butt joint's gap is a hole; a jump without one is a step (lap), not a gap.
    const double jump = dv >= min_jump_px ? dv : 0;
    const double score = du - 1 >= config.min_gap_px ? du : jump;
    if (score > best) best = score, left_end = static_cast<int>(i - 1), right_start = static_cast<int>(i);
  }
  if (left_end < config.min_segment_points - 1 || static_cast<int>(n) - right_start < config.min_segment_points)
    return false;
  return best > 0;
}

PieceFitter::PieceFitter(const FeatureSettings& config, int width)
    : cfg_(config), inliers_(static_cast<std::size_t>(width), 0) {}

bool PieceFitter::fit(const LocatorInput& in, int left_end, int right_start, bool step_only, StripePieces& pieces,
                      FrameResult& out) noexcept {
  const double* u = in.measured.u.data();
  const double* v = in.measured.v.data();
  const double reach = kCornerWindowArms * cfg_.d2_step_px;
  Line2* lines = pieces.lines;
  for (int s = 0; s < 2; ++s) {
    std::size_t from = s == 0 ? 0 : uz(right_start), to = s == 0 ? uz(left_end) + 1 : in.measured.size;
    if (s == 0)
      while (from < to && u[from] < u[uz(left_end)] - reach) ++from;
    else
      while (to > from && u[to - 1] > u[uz(right_start)] + reach) --to;
    const std::size_t m = to - from;
    auto l =
        ransac_line({u + from, m}, {v + from, m}, cfg_.ransac_inlier_px, cfg_.ransac_iterations, {inliers_.data(), m});
    if (!l) return no_features(out, "a stripe piece beside the break cannot be fitted");
    lines[s] = *l;
  }
  pieces.split[0] = left_end, pieces.split[1] = right_start;
  int le = left_end, rs = right_start;
  if (!step_only) {
    const double tol = 2 * cfg_.ransac_inlier_px;
    const int n = static_cast<int>(in.measured.size);
    le = inner_end(in.measured, lines[0], le, -1, 0, rs - 1, tol);
    rs = inner_end(in.measured, lines[1], rs, +1, le + 1, n - 1, tol);
  }
  const double ul = u[uz(le)], ur = u[uz(rs)];
  const Vec2 el = on_line(lines[0], ul), er = on_line(lines[1], ur);
  pieces.ends[0] = step_only ? el : piece_end(in.frame, lines[0], el, +1, in.background);
  pieces.ends[1] = step_only ? er : piece_end(in.frame, lines[1], er, -1, in.background);
  pieces.confidence = 1.0 / (1.0 + (lines[0].rms + lines[1].rms) / cfg_.ransac_inlier_px);
  out.main_line = lines[0].inliers >= lines[1].inliers ? lines[0] : lines[1];
  out.has_main_line = true;
  const auto ha = in.sensor.pixel_to_camera(pieces.ends[0]), hb = in.sensor.pixel_to_camera(pieces.ends[1]);
  if (!ha || !hb) return no_features(out, "the stripe ends do not triangulate");
  pieces.ends_xyz[0] = ha.point, pieces.ends_xyz[1] = hb.point;
  return true;
}

}  // namespace seamtrack::vision
