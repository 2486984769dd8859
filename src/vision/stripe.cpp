#include "seamtrack/vision/stripe.hpp"

#include <algorithm>
#include <cmath>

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

ColumnPeak find_column_peak(std::span<const std::uint8_t> col, float threshold, float background,
                            float centroid_level, int max_width, std::span<const float> taps, int radius,
                            std::span<float> scratch) noexcept {
  ColumnPeak out;
  const int n = static_cast<int>(col.size());
  const int t = static_cast<int>(threshold);
  // Runs above the threshold; a one-pixel dip (speckle) does not split a run.
  int best_start = -1, best_end = -1, start = -1, last_above = -2;
  long area = 0, best_area = 0;
  for (int i = 0; i < n; ++i) {
    const int g = col[static_cast<std::size_t>(i)];
    if (g > t) {
      if (i - last_above > 2) {
        if (start >= 0 && area > best_area) best_area = area, best_start = start, best_end = last_above;
        start = i, area = 0;
      }
      area += g - t;
      last_above = i;
    }
  }
  if (start >= 0 && area > best_area) best_area = area, best_start = start, best_end = last_above;
  if (best_start < 0) return out;
  out.width = best_end - best_start + 1;
  if (out.width > max_width) {
    out.too_wide = true;
    return out;
  }
  // Smooth only around the main peak.
  const int pad = radius + 2 + out.width;
  const int lo = std::max(0, best_start - pad), hi = std::min(n - 1, best_end + pad);
  float* s = scratch.data();
  for (int i = lo; i <= hi; ++i) {
    float acc = 0;
    for (int k = -radius; k <= radius; ++k) {
      const int j = std::clamp(i + k, 0, n - 1);
      acc += taps[static_cast<std::size_t>(k + radius)] * col[static_cast<std::size_t>(j)];
    }
    s[i] = acc;
  }
  int peak = best_start;
  for (int i = best_start; i <= best_end; ++i)
    if (s[i] > s[peak]) peak = i;
  out.amplitude = s[peak] - background;
  if (out.amplitude <= 0) return out;
  // Centroid over the contiguous part above the centroid level: symmetric, so unbiased.
  const float tw = background + centroid_level * out.amplitude;
  double sw = 0, swi = 0;
  for (int i = peak; i >= lo && s[i] > tw; --i) sw += s[i] - tw, swi += (s[i] - tw) * i;
  for (int i = peak + 1; i <= hi && s[i] > tw; ++i) sw += s[i] - tw, swi += (s[i] - tw) * i;
  if (sw <= 0) return out;
  out.centre = static_cast<float>(swi / sw);
  // Edges of the binary stripe: threshold crossings, interpolated.
  const float tb = std::min(threshold, background + 0.5f * out.amplitude);
  int i = peak;
  while (i > lo && s[i - 1] > tb) --i;
  out.upper = i > lo ? static_cast<float>(i - 1) + (tb - s[i - 1]) / (s[i] - s[i - 1]) : static_cast<float>(i);
  i = peak;
  while (i < hi && s[i + 1] > tb) ++i;
  out.lower = i < hi ? static_cast<float>(i) + (s[i] - tb) / (s[i] - s[i + 1]) : static_cast<float>(i);
  out.found = true;
  return out;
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
    std::nth_element(near, near + m / 2, near + m);
    float med = near[m / 2];
    if (m % 2 == 0) {
      const float lower = *std::max_element(near, near + m / 2);
      med = 0.5f * (med + lower);
    }
    if (std::abs(line.v[ci] - med) > max_jump) line.state[ci] = CentreState::rejected;
  }
  // A "rejected" mark above is provisional; measured neighbours were compared with it
  // as measured, which keeps the test symmetric.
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
