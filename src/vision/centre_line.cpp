#include "seamtrack/vision/centre_line.hpp"

#include <algorithm>
#include <cmath>

#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/pipeline.hpp"
#include "seamtrack/vision/stripe.hpp"

namespace seamtrack::vision {

namespace {
constexpr double kChainFraction = 0.1;               // of the longest stripe chain, see chain_filter
constexpr int kHalfWindow = 5;                       // rows either side of the line across a hole
constexpr int kSlopeBase = 8;                        // columns: the chain end's slope for extrapolating
constexpr int kAnchorShare = 3;                      // an anchor chain: at least 1 / kAnchorShare of the longest
constexpr int kUnderIsland = 5, kUnderIslandOf = 4;  // the stripe found under 4/5 of an island: it gives way
constexpr int kRefillPasses = 3;                     // a refilled hole joins its anchors; the next pass reaches further
// A steep stripe (|dv/du| above this over +-2 columns) is measured across rows too: a
// column cuts it along its length, so a corner or the end of a face within the cut's
// reach pulls the column's centre along the stripe by pixels.
constexpr double kSteepSlope = 1.0;
constexpr int kMinRowCuts = 3;        // rows with a centre, for the local line
constexpr double kRowFitPx = 0.5;     // a row centre further off the local line is dropped
constexpr double kMaxRowShiftPx = 4;  // the refined centre at most this far (along v) beyond the slope's reach
// A column cut this many times the stripe's median cut (widened by the local slope) is
// the stripe run into glare (the arc's glow, a glint beside it): its centre is pulled
// towards the glare (random scenes: 30-58 px cuts 9 px off beside an 11 px stripe; at
// 2.5 the realistic preset's speckled, ghosted stripe lost right columns).
constexpr float kGlareCut = 3.5f;
constexpr int kGlareSlopeColumns = 3;  // the slope from the measured centres this far each side
}  // namespace

CentreLineExtractor::CentreLineExtractor(const VisionSettings& config, int width, int height)
    : cfg_(config.stripe),
      min_chain_points_(config.features.min_segment_points),
      chain_bridge_gap_(config.features.max_gap_px),
      width_(width),
      height_(height) {
  const auto w = uz(width), h = uz(height);
  column_minimum_.assign(h, 0);
  cuts_.assign(w, 0);
  glare_.assign(w, 0);
  column_current_.assign(h, 0);
  smoothed_.assign(std::max(h, w), 0);  // a column, or steep_refine's row cut
  radius_ = gaussian_kernel(config.preprocess.smooth_sigma, taps_);
  for (Polyline* p : {&points_.measured, &points_.middle, &points_.centre}) p->u.assign(w, 0), p->v.assign(w, 0);
}

bool CentreLineExtractor::run(const common::ImageView& f, const TemporalMinimum& previous, const Preprocessor& area,
                              const RegionOfInterest* roi, FrameResult& out) noexcept {
  auto& cl = out.centre;
  const PixelBox& box = area.target_area();
  const Source src{f, previous, area};
  std::fill(cl.state.begin(), cl.state.end(), CentreState::none);
  cl.first = box.x0, cl.last = box.x1;
  int measured = 0;
  for (int c = box.x0; c <= box.x1; ++c) {
    int lo = box.y0, hi = box.y1;
    if (roi) lo = std::max(lo, roi->lo[uz(c)]), hi = std::min(hi, roi->hi[uz(c)]);
    if (hi - lo < 2) continue;
    measured += measure_column(src, c, lo, hi, -1, cl);
  }
  const int need = std::max(cfg_.min_valid_columns, static_cast<int>(cfg_.min_valid_fraction * (box.x1 - box.x0 + 1)));
  if (measured < need) {
    out.status = Status::no_stripe, out.reason = "too few columns with a stripe peak";
    return false;
  }
  reject_glare_cuts(cl);
  neighbour_criterion(cl, cfg_.neighbour_window, cfg_.neighbour_max_jump_px);
  chain_filter(cl, cfg_.neighbour_max_jump_px, min_chain_points_, kChainFraction, chain_bridge_gap_);
  refill_holes(src, cl);
  if (cfg_.steger)
    steger_refine(f, cl);
  else
    steep_refine(src, cl);
  interpolate_gaps(cl, cfg_.max_interpolation_gap_px);
  fill_points(cl);
  if (static_cast<int>(points_.measured.size) < need) {
    out.status = Status::no_stripe, out.reason = "too few consistent stripe columns";
    return false;
  }
  return true;
}

// Columns whose cut is far wider than the stripe's (for its local slope): the run merged
// with glare, its centre pulled off the stripe. A steep face's long cut has the slope.
void CentreLineExtractor::reject_glare_cuts(CentreLine& cl) noexcept {
  std::size_t n = 0;
  for (int c = cl.first; c <= cl.last; ++c)
    if (cl.state[uz(c)] == CentreState::measured) cuts_[n++] = cl.lower[uz(c)] - cl.upper[uz(c)];
  if (n < 3) return;
  const auto mid = cuts_.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(cuts_.begin(), mid, cuts_.begin() + static_cast<std::ptrdiff_t>(n));
  const float typical = *mid;
  // The slope at c from the nearest measured centres up to kGlareSlopeColumns each side.
  const auto slope = [&](int c) {
    int a = -1, b = -1;
    for (int k = 1; k <= kGlareSlopeColumns && a < 0; ++k)
      if (c - k >= cl.first && cl.state[uz(c - k)] == CentreState::measured) a = c - k;
    for (int k = 1; k <= kGlareSlopeColumns && b < 0; ++k)
      if (c + k <= cl.last && cl.state[uz(c + k)] == CentreState::measured) b = c + k;
    if (a < 0 && b < 0) return 0.0f;
    if (a < 0) a = c;
    if (b < 0) b = c;
    return (cl.v[uz(b)] - cl.v[uz(a)]) / static_cast<float>(b - a);
  };
  // Marked after all are judged, so a glare column's neighbours still give its slope.
  for (int c = cl.first; c <= cl.last; ++c) {
    if (cl.state[uz(c)] != CentreState::measured) continue;
    const float s = slope(c), cut = cl.lower[uz(c)] - cl.upper[uz(c)];
    glare_[uz(c)] = cut > kGlareCut * typical * std::sqrt(1 + s * s);
  }
  for (int c = cl.first; c <= cl.last; ++c)
    if (cl.state[uz(c)] == CentreState::measured && glare_[uz(c)]) cl.state[uz(c)] = CentreState::rejected;
}

// Measured centres for fits; centre and middle line incl. interpolation.
void CentreLineExtractor::fill_points(const CentreLine& cl) noexcept {
  Polyline &pm = points_.measured, &mid = points_.middle, &ctr = points_.centre;
  std::size_t n = 0, m = 0;
  for (int c = cl.first; c <= cl.last; ++c) {
    const auto ci = uz(c);
    if (cl.state[ci] == CentreState::measured) pm.u[n] = cl.u[ci], pm.v[n] = cl.v[ci], ++n;
    if (cl.state[ci] == CentreState::measured || cl.state[ci] == CentreState::interpolated) {
      mid.u[m] = c;
      mid.v[m] = 0.5 * (cl.upper[ci] + cl.lower[ci]);
      ctr.u[m] = cl.u[ci], ctr.v[m] = cl.v[ci];
      ++m;
    }
  }
  pm.size = n;
  mid.size = ctr.size = m;
}

// The main peak of column `col` in rows [lo, hi] into the centre line; with
// near >= 0 only when its centre is within neighbour_max_jump_px of row `near`.
bool CentreLineExtractor::measure_column(const Source& s, int col, int lo, int hi, float near,
                                         CentreLine& cl) noexcept {
  const int n = hi - lo + 1;
  s.previous.gather_column(s.frame, col, lo, hi, column_minimum_.data(), column_current_.data());
  const bool crossings = cfg_.centre == StripeCentre::crossings;
  const ColumnPeak pk =
      find_column_peak({column_minimum_.data(), uz(n)}, {column_current_.data(), uz(n)}, s.area.threshold(col),
                       static_cast<float>(s.area.background()),
                       static_cast<float>(crossings ? cfg_.crossing_level : cfg_.centroid_level), cfg_.max_width_px,
                       {taps_, uz(2 * radius_ + 1)}, radius_, {smoothed_.data(), uz(n)},
                       crossings ? CentreMode::crossings : CentreMode::centroid, static_cast<float>(cfg_.skew));
  if (!pk.found || (near >= 0 && std::abs(static_cast<float>(lo) + pk.centre - near) > cfg_.neighbour_max_jump_px))
    return false;
  const auto ci = uz(col);
  cl.u[ci] = static_cast<float>(col);
  cl.v[ci] = static_cast<float>(lo) + pk.centre;
  cl.upper[ci] = static_cast<float>(lo) + pk.upper;
  cl.lower[ci] = static_cast<float>(lo) + pk.lower;
  cl.amplitude[ci] = pk.amplitude;
  cl.state[ci] = CentreState::measured;
  return true;
}

// Between two long chains (or beyond the first or last one, on its extrapolation),
// a hole whose columns' main peak was something brighter (spatter, a glint): look
// again in a narrow window on the line across the hole. The hole may hold a short
// chain of its own (a spatter streak, an island off the line); when the stripe is
// found under most of it, the island was on top of the stripe and gives way. A real
// gap (a butt joint's) stays dark on the line; a piece of the joint off the line (a
// groove wall) has no stripe under it, and stays.
void CentreLineExtractor::refill_holes(const Source& s, CentreLine& cl) noexcept {
  const double jump = cfg_.neighbour_max_jump_px;
  // Anchors: the chains of at least kAnchorShare of the longest (spatter streaks run to
  // tens of columns, so a fixed length would not tell them from the stripe).
  for (int pass = 0; pass < kRefillPasses; ++pass) {
    // Holes between any two measured columns first (no island inside).
    int prev = -1;
    for (int c = cl.first; c <= cl.last; ++c) {
      if (cl.state[uz(c)] != CentreState::measured) continue;
      if (prev >= 0 && c - prev > 1) bridge(s, prev, c, cl.v[uz(prev)], cl.v[uz(c)], cl);
      prev = c;
    }
    int longest = 0;
    for (int c = cl.first; c <= cl.last; ++c) {
      if (cl.state[uz(c)] != CentreState::measured) continue;
      int end = c;
      longest = std::max(longest, chain_from(cl, c, jump, end));
      c = end;
    }
    const int anchor = std::max(kIslandFactor * min_chain_points_, longest / kAnchorShare);
    bool changed = false;
    int prev_end = -1, first_start = -1, last_start = -1, last_end = -1;
    for (int c = cl.first; c <= cl.last; ++c) {
      if (cl.state[uz(c)] != CentreState::measured) continue;
      int end = c;
      if (chain_from(cl, c, jump, end) >= anchor) {
        if (prev_end >= 0) changed |= bridge(s, prev_end, c, cl.v[uz(prev_end)], cl.v[uz(c)], cl);
        if (first_start < 0) first_start = c;
        prev_end = end, last_start = c, last_end = end;
      }
      c = end;
    }
    if (first_start < 0) return;
    // Beyond the ends: on the line through the end and a measured point up to kSlopeBase columns in.
    auto extrapolate = [&](int from, int inner, int to) {
      while (inner != from && cl.state[uz(inner)] != CentreState::measured) inner += inner < from ? 1 : -1;
      if (inner == from) return false;
      const double slope = (cl.v[uz(from)] - cl.v[uz(inner)]) / static_cast<double>(from - inner);
      const int a = std::min(from, to), b = std::max(from, to);
      return bridge(s, a, b, static_cast<float>(cl.v[uz(from)] + slope * (a - from)),
                    static_cast<float>(cl.v[uz(from)] + slope * (b - from)), cl);
    };
    const int lead = std::max(cl.first - 1, first_start - kMaxHole - 1);
    if (lead < first_start - 1) changed |= extrapolate(first_start, std::min(last_end, first_start + kSlopeBase), lead);
    const int tail = std::min(cl.last + 1, last_end + kMaxHole + 1);
    if (tail > last_end + 1) changed |= extrapolate(last_end, std::max(last_start, last_end - kSlopeBase), tail);
    // The outer anchors' first columns may be a spatter streak they linked into at a kink
    // (a streak crossing the stripe, brighter than it): the line from further in, across them.
    const int streak = kIslandFactor * min_chain_points_;
    if (last_end - first_start > 3 * streak) {
      int from = first_start + streak, to = last_end - streak;
      while (from < last_end && cl.state[uz(from)] != CentreState::measured) ++from;
      while (to > first_start && cl.state[uz(to)] != CentreState::measured) --to;
      // Only a tail that leaves the line after a hole (a stripe on its line is left as measured).
      const auto off_line = [&](int at, int inner, int end) {
        while (inner != at && cl.state[uz(inner)] != CentreState::measured) inner += inner < at ? 1 : -1;
        if (inner == at) return false;
        const double slope = (cl.v[uz(at)] - cl.v[uz(inner)]) / static_cast<double>(at - inner);
        int off = 0, all = 0, holes = 0;
        for (int k = std::min(at, end); k <= std::max(at, end); ++k) {
          if (k == at) continue;
          if (cl.state[uz(k)] != CentreState::measured) {
            ++holes;
            continue;
          }
          ++all;
          off += std::abs(cl.v[uz(k)] - cl.v[uz(at)] - slope * (k - at)) > jump;
        }
        // The streak joins the stripe across a hole where it crosses it; a joint's corner
        // (a fillet's web off the flange's line) runs on without one.
        return 2 * off >= all && all > 0 && holes > 0;
      };
      const int in_from = std::min(last_end, from + kSlopeBase), in_to = std::max(first_start, to - kSlopeBase);
      if (off_line(from, in_from, first_start))
        changed |= extrapolate(from, in_from, std::max(cl.first - 1, from - kMaxHole - 1));
      if (off_line(to, in_to, last_end)) changed |= extrapolate(to, in_to, std::min(cl.last + 1, to + kMaxHole + 1));
    }
    if (!changed) return;
  }
}

// The columns strictly between a and b (at most kMaxHole), re-measured near the line
// from (a, va) to (b, vb); a or b may lie just outside the searched columns.
bool CentreLineExtractor::bridge(const Source& s, int a, int b, float va, float vb, CentreLine& cl) noexcept {
  if (b - a - 1 < 1 || b - a - 1 > kMaxHole) return false;
  const int k0 = std::max(a + 1, cl.first), k1 = std::min(b - 1, cl.last);
  int island = 0, rejected = 0;
  for (int k = k0; k <= k1; ++k) {
    island += cl.state[uz(k)] == CentreState::measured;
    rejected += cl.state[uz(k)] == CentreState::rejected;
  }
  if (island == 0 && rejected == 0) return false;  // nothing competed with the stripe here
  // Kept for the case the stripe is not under the island.
  for (int k = k0; k <= k1; ++k) {
    const auto i = uz(k - k0), ki = uz(k);
    saved_v_[i] = cl.v[ki], saved_u_[i] = cl.u[ki], saved_upper_[i] = cl.upper[ki], saved_lower_[i] = cl.lower[ki];
    saved_amplitude_[i] = cl.amplitude[ki], saved_state_[i] = cl.state[ki];
  }
  int found = 0;
  for (int k = k0; k <= k1; ++k) {
    const float v = va + (vb - va) * static_cast<float>(k - a) / static_cast<float>(b - a);
    const int lo = std::max(0, static_cast<int>(v) - kHalfWindow);
    const int hi = std::min(height_ - 1, static_cast<int>(v) + 1 + kHalfWindow);
    const CentreState before = cl.state[uz(k)];
    if (before == CentreState::measured) cl.state[uz(k)] = CentreState::rejected;
    if (v >= 0 && v < static_cast<float>(height_) && measure_column(s, k, lo, hi, v, cl)) ++found;
  }
  if (island == 0 || kUnderIsland * found >= island * kUnderIslandOf) return found > 0;  // the stripe was under it
  for (int k = k0; k <= k1; ++k) {
    const auto i = uz(k - k0), ki = uz(k);
    cl.v[ki] = saved_v_[i], cl.u[ki] = saved_u_[i], cl.upper[ki] = saved_upper_[i], cl.lower[ki] = saved_lower_[i];
    cl.amplitude[ki] = saved_amplitude_[i], cl.state[ki] = saved_state_[i];
  }
  return false;
}

// Where the stripe is steep, the column's centre moved onto the stripe's centre line
// as row cuts see it: the rows crossing the stripe near the column's centre, each row's
// centre (the skewed side: the stripe's far side, +v, is to the left of a stripe falling
// to the right), a least-squares line u(v) through them, and v where it crosses the
// column. Row cuts are narrow where column cuts are long, so a corner next to the
// column (a groove's edge or root) reaches far fewer of them.
void CentreLineExtractor::steep_refine(const Source& s, CentreLine& cl) noexcept {
  const bool crossings = cfg_.centre == StripeCentre::crossings;
  for (int c = cl.first + 2; c <= cl.last - 2; ++c) {
    const auto ci = uz(c);
    if (cl.state[ci] != CentreState::measured) continue;
    const auto a = uz(c - 2), b = uz(c + 2);
    if (cl.state[a] != CentreState::measured || cl.state[b] != CentreState::measured) continue;
    const double slope = (cl.v[b] - cl.v[a]) / 4.0;
    if (std::abs(slope) <= kSteepSlope) continue;
    // Rows over about +-1.5 columns of the stripe; each row's window: the row cut's
    // width (the column cut's over the slope) and a margin.
    const double vc = cl.v[ci], k = 1.0 / slope;  // du/dv along the stripe
    const int reach = std::clamp(static_cast<int>(std::ceil(1.5 * std::abs(slope))), 3, 12);
    const int half = std::clamp(static_cast<int>(std::ceil((cl.lower[ci] - cl.upper[ci]) * std::abs(k))) + 6, 6,
                                cfg_.max_width_px / 2);
    // The far side (+v) of a stripe falling to the right (k > 0) lies at -u.
    const float row_skew = static_cast<float>(k > 0 ? 1.0 / cfg_.skew : cfg_.skew);
    int n = 0;
    for (int r = static_cast<int>(std::floor(vc)) - reach; r <= static_cast<int>(std::ceil(vc)) + reach; ++r) {
      if (r < 0 || r >= height_ || n >= kMaxRowCuts) continue;
      const double ue = c + (r - vc) * k;
      const int lo = std::max(0, static_cast<int>(std::floor(ue)) - half),
                hi = std::min(width_ - 1, static_cast<int>(std::ceil(ue)) + half);
      if (hi - lo < 4) continue;
      const std::uint8_t* row = s.frame.row(r);
      const ColumnPeak pk =
          find_column_peak({row + lo, uz(hi - lo + 1)}, {row + lo, uz(hi - lo + 1)}, s.area.threshold(c),
                           static_cast<float>(s.area.background()),
                           static_cast<float>(crossings ? cfg_.crossing_level : cfg_.centroid_level), cfg_.max_width_px,
                           {taps_, uz(2 * radius_ + 1)}, radius_, {smoothed_.data(), uz(hi - lo + 1)},
                           crossings ? CentreMode::crossings : CentreMode::centroid, row_skew);
      if (!pk.found) continue;
      row_v_[uz(n)] = r, row_u_[uz(n)] = lo + pk.centre, ++n;
    }
    // u = p + q (v - vc), least squares; the row farthest off dropped while off by more than kRowFitPx.
    double p = 0, q = 0;
    bool fitted = false;
    while (n >= kMinRowCuts) {
      double sv = 0, su = 0, svv = 0, svu = 0;
      for (int i = 0; i < n; ++i) {
        const double dv = row_v_[uz(i)] - vc;
        sv += dv, su += row_u_[uz(i)], svv += dv * dv, svu += dv * row_u_[uz(i)];
      }
      const double det = n * svv - sv * sv;
      if (det <= 0) break;
      q = (n * svu - sv * su) / det, p = (su - q * sv) / n;
      int worst = 0;
      double worst_d = 0;
      for (int i = 0; i < n; ++i)
        if (const double d = std::abs(row_u_[uz(i)] - p - q * (row_v_[uz(i)] - vc)); d > worst_d)
          worst_d = d, worst = i;
      if (worst_d <= kRowFitPx) {
        fitted = true;
        break;
      }
      row_u_[uz(worst)] = row_u_[uz(n - 1)], row_v_[uz(worst)] = row_v_[uz(n - 1)], --n;
    }
    // The rows must see the stripe at the column's slope (same sign, not flatter than 1).
    if (!fitted || !(q * k > 0) || std::abs(q) >= 1.0) continue;
    const double v = vc + (c - p) / q;
    if (std::abs(v - vc) > kMaxRowShiftPx + std::abs(slope)) continue;
    cl.v[ci] = static_cast<float>(v);
  }
}

// Where the stripe is wide (speckle, defocus) or steep, a column cut is a poor
// cross-section: Steger's ridge point, along the stripe's normal, replaces the centroid.
void CentreLineExtractor::steger_refine(const common::ImageView& f, CentreLine& cl) const noexcept {
  for (int c = cl.first + 2; c <= cl.last - 2; ++c) {
    const auto ci = uz(c);
    if (cl.state[ci] != CentreState::measured) continue;
    const auto a = uz(c - 2), b = uz(c + 2);
    const bool slope_known = cl.state[a] == CentreState::measured && cl.state[b] == CentreState::measured;
    const double slope = slope_known ? std::abs(cl.v[b] - cl.v[a]) / 4.0 : 0.0;
    const double width = cl.lower[ci] - cl.upper[ci];
    if (width <= cfg_.steger_wide_px && slope <= cfg_.steger_steep_slope) continue;
    const double sigma = std::clamp(width / (2 * std::sqrt(3.0)) / std::sqrt(1 + slope * slope), 1.0, 5.0);
    RidgePoint rp;
    if (!steger_point(f.data, f.stride, width_, height_, static_cast<int>(std::lround(cl.v[ci])), c, sigma, rp))
      continue;
    if (std::hypot(rp.u - c, rp.v - cl.v[ci]) > 1.5) continue;  // not this stripe's ridge
    cl.u[ci] = static_cast<float>(rp.u);
    cl.v[ci] = static_cast<float>(rp.v);
  }
}

}  // namespace seamtrack::vision
