#include "seamtrack/vision/stripe.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace seamtrack::vision {

void CentreLine::resize(int width) {
  const auto n = static_cast<std::size_t>(width);
  u.assign(n, 0.f);
  v.assign(n, 0.f);
  amplitude.assign(n, 0.f);
  upper.assign(n, 0.f);
  lower.assign(n, 0.f);
  state.assign(n, CentreState::none);
  first = 0;
  last = -1;
}

int gaussian_kernel(double sigma, std::span<float> taps) noexcept {
  int r = static_cast<int>(std::ceil(3 * sigma));
  r = std::min(r, std::min(15, static_cast<int>(taps.size() / 2)));
  double sum = 0;
  for (int k = -r; k <= r; ++k) sum += std::exp(-0.5 * k * k / (sigma * sigma));
  for (int k = -r; k <= r; ++k)
    taps[static_cast<std::size_t>(k + r)] = static_cast<float>(std::exp(-0.5 * k * k / (sigma * sigma)) / sum);
  return r;
}

namespace {

// Crossings of level t before / after the peak of the profile s over [lo, hi],
// interpolated linearly (the end row when the profile stays above t there).
float crossing_before(const float* s, int lo, int peak, float t) noexcept {
  int i = peak;
  while (i > lo && s[i - 1] > t) --i;
  return i > lo ? static_cast<float>(i - 1) + (t - s[i - 1]) / (s[i] - s[i - 1]) : static_cast<float>(i);
}
float crossing_after(const float* s, int hi, int peak, float t) noexcept {
  int i = peak;
  while (i < hi && s[i + 1] > t) ++i;
  return i < hi ? static_cast<float>(i) + (s[i] - t) / (s[i] - s[i + 1]) : static_cast<float>(i);
}

}  // namespace

ColumnPeak find_column_peak(std::span<const std::uint8_t> col, std::span<const std::uint8_t> measure, float threshold,
                            float background, float level, int max_width, std::span<const float> taps, int radius,
                            std::span<float> scratch, CentreMode mode, float skew) noexcept {
  ColumnPeak out;
  const int n = static_cast<int>(col.size());
  const int t = static_cast<int>(threshold);
  // Runs above the threshold; a one-pixel dip (speckle) does not split a run.
  // Runs wider than max_width are glare (arc glow, reflections): never the main peak.
  int best_start = -1, best_end = -1, start = -1, last_above = -2;
  long area = 0, best_area = 0;
  bool wide = false;
  // A run cut by the window's first or last row is glare reaching beyond it (an arc
  // glow's rim in the tracked ROI), not a stripe: the stripe sits inside its window.
  auto close_run = [&] {
    if (start < 0) return;
    if (last_above - start + 1 > max_width || start == 0 || last_above == n - 1)
      wide = true;
    else if (area > best_area)
      best_area = area, best_start = start, best_end = last_above;
  };
  for (int i = 0; i < n; ++i) {
    const int g = col[static_cast<std::size_t>(i)];
    if (g > t) {
      if (i - last_above > 2) {
        close_run();
        start = i, area = 0;
      }
      area += g - t;
      last_above = i;
    }
  }
  close_run();
  if (best_start < 0) {
    out.too_wide = wide;
    return out;
  }
  out.width = best_end - best_start + 1;
  // Smooth only around the main peak (and a little beyond, for the centroid's tails).
  const int pad = 4;
  const int lo = std::max(0, best_start - pad), hi = std::min(n - 1, best_end + pad);
  float* s = scratch.data();
  const float* tp = taps.data() + radius;
  // The rows within the radius of the window's ends clamp.
  const int ilo = std::max(lo, radius), ihi = std::min(hi, n - 1 - radius);
  for (int i = lo; i <= hi; ++i) {
    if (i >= ilo && i <= ihi) {
      i = ihi;
      continue;
    }
    float acc = 0;
    for (int k = -radius; k <= radius; ++k)
      acc += tp[k] * measure[static_cast<std::size_t>(std::clamp(i + k, 0, n - 1))];
    s[i] = acc;
  }
  int ri = ilo;
#if defined(__SSE2__)
  // Four rows at once (SSE2, no FMA: each lane sums exactly like the scalar loop).
  const __m128i zero = _mm_setzero_si128();
  for (; ri + 3 <= ihi; ri += 4) {
    __m128 acc = _mm_setzero_ps();
    for (int k = -radius; k <= radius; ++k) {
      std::int32_t four;
      std::memcpy(&four, measure.data() + ri + k, 4);
      const __m128i px = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(four), zero), zero);
      acc = _mm_add_ps(acc, _mm_mul_ps(_mm_set1_ps(tp[k]), _mm_cvtepi32_ps(px)));
    }
    _mm_storeu_ps(s + ri, acc);
  }
#endif
  for (; ri <= ihi; ++ri) {
    float acc = 0;
    const std::uint8_t* m = measure.data() + ri;
    for (int k = -radius; k <= radius; ++k) acc += tp[k] * m[k];
    s[ri] = acc;
  }
  int peak = best_start;
  for (int i = std::max(lo, best_start - 2); i <= std::min(hi, best_end + 2); ++i)
    if (s[i] > s[peak]) peak = i;
  out.amplitude = s[peak] - background;
  if (out.amplitude <= 0) return out;
  // Crossings of level t on each side of the peak, interpolated linearly (at the
  // smoothing window's end when the profile stays above t).
  auto crossing_lo = [&](float level_t) { return crossing_before(s, lo, peak, level_t); };
  auto crossing_hi = [&](float level_t) { return crossing_after(s, hi, peak, level_t); };
  const float tw = background + level * out.amplitude;
  if (mode == CentreMode::crossings) {
    const float x0 = crossing_lo(tw), x1 = crossing_hi(tw);
    out.centre = x0 + (x1 - x0) / (1 + skew);
  } else {
    // Centroid over the contiguous part above the level: symmetric, so unbiased on a symmetric profile.
    double sw = 0, swi = 0;
    for (int i = peak; i >= lo && s[i] > tw; --i) sw += s[i] - tw, swi += (s[i] - tw) * i;
    for (int i = peak + 1; i <= hi && s[i] > tw; ++i) sw += s[i] - tw, swi += (s[i] - tw) * i;
    if (sw <= 0) return out;
    out.centre = static_cast<float>(swi / sw);
  }
  // Edges of the binary stripe: threshold crossings, interpolated.
  const float tb = std::min(threshold, background + 0.5f * out.amplitude);
  out.upper = crossing_lo(tb);
  out.lower = crossing_hi(tb);
  out.found = true;
  return out;
}

namespace {

// The crossing of level t on the flank walking from the peak in direction dir,
// on a Gaussian through three samples (a parabola in log(s - B)): exact for a
// Gaussian flank, where the linear chord widens a narrow flank (1.5 px sigma) by
// up to 0.1 px. Samples at or above `clip` (saturated) are not used. NaN when the
// flank leaves [0, n).
float flank_crossing(const float* s, int n, int peak, int dir, float t, float background, float clip) noexcept {
  int a = peak;
  while (a + dir >= 0 && a + dir < n && s[a + dir] > t) a += dir;
  const int b = a + dir;
  if (b < 0 || b >= n) return std::numeric_limits<float>::quiet_NaN();
  const float linear = static_cast<float>(a) + static_cast<float>(dir) * (s[a] - t) / (s[a] - s[b]);
  auto usable = [&](int i) { return i >= 0 && i < n && s[i] < clip && s[i] > background; };
  // Three consecutive usable rows nearest the crossing: around a, around b, or
  // beyond b when a is saturated (extrapolated from the flank below the clip).
  for (const int m : {a, b, b + dir}) {
    if (!usable(m - 1) || !usable(m) || !usable(m + 1)) continue;
    const double l0 = std::log(s[m - 1] - background), l1 = std::log(s[m] - background),
                 l2 = std::log(s[m + 1] - background);
    const double qa = 0.5 * (l0 - 2 * l1 + l2), qb = 0.5 * (l2 - l0), qc = l1 - std::log(t - background);
    const double disc = qb * qb - 4 * qa * qc;
    if (qa >= 0 || disc < 0) continue;
    // Of the two roots, the one on the flank's outer side of the vertex; it lies between a and b.
    const float g = static_cast<float>(m + (-qb - static_cast<double>(dir) * std::sqrt(disc)) / (2 * qa));
    if (std::abs(g - 0.5f * static_cast<float>(a + b)) <= 0.75f) return g;
  }
  return linear;
}

}  // namespace

bool column_skew(std::span<const std::uint8_t> col, int near, float background, float hi_level, float lo_level,
                 std::span<const float> taps, int radius, std::span<float> scratch, float& skew) noexcept {
  const int n = static_cast<int>(col.size());
  if (n < 3 || near < 1 || near > n - 2) return false;
  float* s = scratch.data();
  const float* tp = taps.data() + radius;
  for (int i = 0; i < n; ++i) {
    float acc = 0;
    for (int k = -radius; k <= radius; ++k) acc += tp[k] * col[static_cast<std::size_t>(std::clamp(i + k, 0, n - 1))];
    s[i] = acc;
  }
  int peak = near;
  for (int i = near - 2; i <= near + 2; ++i)
    if (i >= 0 && i < n && s[i] > s[peak]) peak = i;
  const float amp = s[peak] - background;
  if (amp <= 0) return false;
  // Raw saturation only says which samples to skip when there is no smoothing.
  const float clip = radius == 0 ? 254.5f : std::numeric_limits<float>::infinity();
  const float th = background + hi_level * amp, tl = background + lo_level * amp;
  const float x0h = flank_crossing(s, n, peak, -1, th, background, clip),
              x0l = flank_crossing(s, n, peak, -1, tl, background, clip);
  const float x1h = flank_crossing(s, n, peak, +1, th, background, clip),
              x1l = flank_crossing(s, n, peak, +1, tl, background, clip);
  // A flank cut by the window's end, or levels with no width between them: no measurement.
  if (!(x0h - x0l > 0.05f) || !(x1l - x1h > 0.05f)) return false;
  skew = (x1l - x1h) / (x0h - x0l);
  return true;
}

void neighbour_criterion(CentreLine& line, int window, double max_jump) noexcept {
  float near[64];
  const int w = std::min(window, 32);
  // Decide on the original values, then reject: the order of columns does not matter.
  for (int c = line.first; c <= line.last; ++c) {
    const auto ci = static_cast<std::size_t>(c);
    if (line.state[ci] != CentreState::measured) continue;
    int m = 0;
    for (int k = std::max(line.first, c - w); k <= std::min(line.last, c + w); ++k) {
      const auto ki = static_cast<std::size_t>(k);
      if (k != c && (line.state[ki] == CentreState::measured || line.state[ki] == CentreState::rejected))
        near[m++] = line.v[ki];
    }
    if (m < 2) continue;  // an isolated point: nothing to compare with (the segment checks handle it)
    // Insertion sort: a handful of values (cheaper than nth_element here).
    for (int a = 1; a < m; ++a)
      for (int b = a; b > 0 && near[b - 1] > near[b]; --b) std::swap(near[b - 1], near[b]);
    const float med = m % 2 ? near[m / 2] : 0.5f * (near[m / 2] + near[m / 2 - 1]);
    if (std::abs(line.v[ci] - med) > max_jump) line.state[ci] = CentreState::rejected;
  }
  // A "rejected" mark above is provisional; measured neighbours were compared with it
  // as measured, which keeps the test symmetric.
}

namespace {

// A steep or wide stripe's column cut is long and its centre jitters with speckle:
// half the cut's width is allowed on top.
float column_cut(const CentreLine& line, int a) noexcept {
  return line.lower[static_cast<std::size_t>(a)] - line.upper[static_cast<std::size_t>(a)];
}

bool chain_links(const CentreLine& line, int a, int b, float slope, double max_jump) noexcept {
  const float dv = line.v[static_cast<std::size_t>(b)] - line.v[static_cast<std::size_t>(a)];
  return b - a <= 3 && std::abs(dv - slope * static_cast<float>(b - a)) <=
                           static_cast<float>(max_jump) * static_cast<float>(b - a) +
                               0.5f * std::max(column_cut(line, a), column_cut(line, b));
}

}  // namespace

int chain_from(const CentreLine& line, int c, double max_jump, int& end) noexcept {
  int count = 1, prev = c;
  float slope = 0;
  for (int k = c + 1; k <= line.last && k - prev <= 3; ++k) {
    if (line.state[static_cast<std::size_t>(k)] != CentreState::measured) continue;
    if (!chain_links(line, prev, k, slope, max_jump)) break;
    slope = 0.5f * slope + 0.5f * (line.v[static_cast<std::size_t>(k)] - line.v[static_cast<std::size_t>(prev)]) /
                               static_cast<float>(k - prev);
    ++count, prev = k;
  }
  end = prev;
  return count;
}

void chain_filter(CentreLine& line, double max_jump, int min_points, double min_fraction, int bridge_gap) noexcept {
  const auto at = [](int c) { return static_cast<std::size_t>(c); };
  auto cut = [&](int a) { return column_cut(line, a); };
  auto link = [&](int a, int b, float slope) { return chain_links(line, a, b, slope, max_jump); };
  // The chain from measured column `c` on: its point count and last column.
  auto walk = [&](int c, int& end) { return chain_from(line, c, max_jump, end); };
  // A piece across a gap of at most bridge_gap columns from a long chain, at that
  // chain's height there (not its slope: a steep piece is not bridged), continues it.
  auto same_height = [&](int a, int b) {
    return b - a - 1 <= bridge_gap &&
           std::abs(line.v[at(b)] - line.v[at(a)]) <= static_cast<float>(max_jump) + 0.5f * std::max(cut(a), cut(b));
  };
  // Pass 1: the longest chain. Pass 2: reject the chains far shorter than it.
  int longest = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const int keep = std::max(min_points, static_cast<int>(min_fraction * longest));
    int first = -1, prev = -1, count = 0, long_end = -1;
    float slope = 0;
    auto close = [&](int end) {
      if (first < 0) return;
      if (pass == 0) return void(longest = std::max(longest, count));
      if (count >= keep) return void(long_end = end);
      if (bridge_gap > 0 && count >= min_points) {
        if (long_end >= 0 && same_height(long_end, first)) return;
        int next = end + 1;
        while (next <= line.last && next - end - 1 <= bridge_gap && line.state[at(next)] != CentreState::measured)
          ++next;
        int next_end = 0;
        if (next <= line.last && same_height(end, next) && walk(next, next_end) >= keep) return;
      }
      for (int k = first; k <= end; ++k)
        if (line.state[at(k)] == CentreState::measured) line.state[at(k)] = CentreState::rejected;
    };
    for (int c = line.first; c <= line.last; ++c) {
      if (line.state[at(c)] != CentreState::measured) continue;
      if (prev >= 0 && link(prev, c, slope)) {
        slope = 0.5f * slope + 0.5f * (line.v[at(c)] - line.v[at(prev)]) / static_cast<float>(c - prev);
        ++count;
      } else {
        close(prev);
        first = c, count = 1, slope = 0;
      }
      prev = c;
    }
    close(prev);
  }
}

void interpolate_gaps(CentreLine& line, int max_gap) noexcept {
  int prev = -1;
  for (int c = line.first; c <= line.last; ++c) {
    const auto ci = static_cast<std::size_t>(c);
    if (line.state[ci] != CentreState::measured) continue;
    const int gap = c - prev - 1;
    if (prev >= 0 && gap > 0 && gap <= max_gap) {
      const auto pi = static_cast<std::size_t>(prev);
      for (int k = prev + 1; k < c; ++k) {
        const auto ki = static_cast<std::size_t>(k);
        const float f = static_cast<float>(k - prev) / static_cast<float>(c - prev);
        line.u[ki] = static_cast<float>(k);
        line.v[ki] = line.v[pi] + f * (line.v[ci] - line.v[pi]);
        line.upper[ki] = line.upper[pi] + f * (line.upper[ci] - line.upper[pi]);
        line.lower[ki] = line.lower[pi] + f * (line.lower[ci] - line.lower[pi]);
        line.amplitude[ki] = 0;
        line.state[ki] = CentreState::interpolated;
      }
    }
    prev = c;
  }
}

}  // namespace seamtrack::vision

namespace seamtrack::vision {

bool steger_point(const std::uint8_t* data, std::size_t stride, int width, int height, int row, int col, double sigma,
                  RidgePoint& out) noexcept {
  const int r = std::min(15, static_cast<int>(std::ceil(3 * sigma)));
  // 1-D Gaussian and its first two derivatives.
  double g0[31], g1[31], g2[31];
  const double s2 = sigma * sigma;
  double norm = 0;
  for (int k = -r; k <= r; ++k) norm += std::exp(-0.5 * k * k / s2);
  for (int k = -r; k <= r; ++k) {
    const double g = std::exp(-0.5 * k * k / s2) / norm;
    g0[k + r] = g;
    g1[k + r] = k / s2 * g;  // applied as a correlation below, hence +k: d/dx of the image
    g2[k + r] = (k * k / s2 - 1) / s2 * g;
  }
  int y = row, x = col;
  for (int iter = 0; iter < 3; ++iter) {
    if (y - r < 0 || y + r >= height || x - r < 0 || x + r >= width) return false;
    // Row-wise responses first (separable): for each window row, sum along x.
    double rx0[31], rx1[31], rx2[31];
    for (int dy = -r; dy <= r; ++dy) {
      const std::uint8_t* p = data + static_cast<std::size_t>(y + dy) * stride + static_cast<std::size_t>(x - r);
      double a0 = 0, a1 = 0, a2 = 0;
      for (int dx = 0; dx <= 2 * r; ++dx) a0 += g0[dx] * p[dx], a1 += g1[dx] * p[dx], a2 += g2[dx] * p[dx];
      rx0[dy + r] = a0, rx1[dy + r] = a1, rx2[dy + r] = a2;
    }
    double gx = 0, gy = 0, gxx = 0, gxy = 0, gyy = 0;
    for (int k = 0; k <= 2 * r; ++k) {
      gx += g0[k] * rx1[k], gy += g1[k] * rx0[k];
      gxx += g0[k] * rx2[k], gyy += g2[k] * rx0[k], gxy += g1[k] * rx1[k];
    }
    // The eigenvalue of larger magnitude and its eigenvector.
    const double tr = gxx + gyy, det = gxx * gyy - gxy * gxy;
    const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
    const double l1 = 0.5 * tr + disc, l2 = 0.5 * tr - disc;
    const double lambda = std::abs(l1) > std::abs(l2) ? l1 : l2;
    if (lambda >= 0) return false;  // a valley or flat: no bright ridge
    double nx = gxy, ny = lambda - gxx;
    if (std::abs(nx) + std::abs(ny) < 1e-12) nx = lambda - gyy, ny = gxy;
    const double nn = std::hypot(nx, ny);
    if (nn < 1e-12) return false;
    nx /= nn, ny /= nn;
    const double t = -(nx * gx + ny * gy) / lambda;
    const double ox = t * nx, oy = t * ny;
    if (std::abs(ox) <= 0.5 && std::abs(oy) <= 0.5) {
      out.u = x + ox, out.v = y + oy, out.strength = -lambda;
      return true;
    }
    x += ox > 0.5 ? 1 : ox < -0.5 ? -1 : 0;
    y += oy > 0.5 ? 1 : oy < -0.5 ? -1 : 0;
  }
  return false;
}

}  // namespace seamtrack::vision
