#include "seamtrack/vision/preprocess.hpp"

#include <algorithm>

#include "seamtrack/vision/index.hpp"
#include "seamtrack/vision/pipeline.hpp"

namespace seamtrack::vision {

namespace {
constexpr int kLevels = 26;  // grey levels of 10 (21): 0..25
}  // namespace

Preprocessor::Preprocessor(const PreprocessSettings& config, int width, int height)
    : cfg_(config), width_(width), height_(height) {
  const auto w = uz(width), h = uz(height);
  row_max_.assign(h, 0);
  const std::size_t grid_columns = w / uz(cfg_.grid_step) + 1;
  column_peak_excess_.assign(grid_columns, 0);
  column_peak_row_.assign(grid_columns, 0);
  column_max_.assign(w, 0);
  const std::size_t bands = w / uz(cfg_.band_width) + 1;
  band_threshold_.assign(bands, 0);
  band_histogram_.assign(bands * kLevels, 0);
}

bool Preprocessor::run(const common::ImageView& f, const TemporalMinimum& previous, const RegionOfInterest* roi,
                       FrameResult& out) noexcept {
  const PixelBox area = roi ? roi->box : PixelBox{0, width_ - 1, 0, height_ - 1};
  if (!find_target_area(f, previous, area, !roi && cfg_.seam_area, out)) return false;  // the ROI is tighter than (31)
  out.search_x0 = target_.x0, out.search_x1 = target_.x1, out.search_y0 = target_.y0, out.search_y1 = target_.y1;
  band_thresholds(f, previous, roi);
  return true;
}

// Background (18), target area (19) and seam area (31).
bool Preprocessor::find_target_area(const common::ImageView& f, const TemporalMinimum& previous, const PixelBox& area,
                                    bool seam_area, FrameResult& out) noexcept {
  const int step = cfg_.grid_step, off = step / 2;
  const int x0 = area.x0, x1 = area.x1, y0 = area.y0, y1 = area.y1;
  const int gx0 = x0 + (off - x0 % step + step) % step;  // first grid column >= x0
  // One pass over the grid lines: the sum for (18), per row the maximum and the
  // sum of its vertical-line pixels (for (19) and (31)), per column the maximum.
  std::uint64_t sum = 0, count = 0;
  std::fill(column_max_.begin() + x0, column_max_.begin() + x1 + 1, std::uint8_t{0});
  const int nv = gx0 <= x1 ? (x1 - gx0) / step + 1 : 0;
  std::int32_t* peak_excess = column_peak_excess_.data();
  std::int32_t* peak_row = column_peak_row_.data();
  std::fill(peak_excess, peak_excess + nv, 0);
  for (int r = y0; r <= y1; ++r) {
    const std::uint8_t* cur = f.data + uz(r) * f.stride;
    const std::uint8_t* pv = previous.row(r);
    std::uint32_t vs = 0;
    std::uint8_t vmax = 0;
    std::uint8_t* cm = column_max_.data();
    if (r % step == off) {
      // A horizontal line: every pixel.
      std::uint32_t rs = 0;
      for (int c = x0; c <= x1; ++c) {
        const std::uint8_t g = pv ? std::min(cur[c], pv[c]) : cur[c];
        rs += g;
        cm[c] = std::max(cm[c], g);
      }
      sum += rs;
      count += uz(x1 - x0 + 1);
      for (int c = gx0; c <= x1; c += step) {
        const std::uint8_t g = pv ? std::min(cur[c], pv[c]) : cur[c];
        vs += g, vmax = std::max(vmax, g);
      }
    } else {
      for (int c = gx0; c <= x1; c += step) {
        const std::uint8_t g = pv ? std::min(cur[c], pv[c]) : cur[c];
        vs += g, vmax = std::max(vmax, g);
        cm[c] = std::max(cm[c], g);
      }
      sum += vs;
      count += uz(nv);
    }
    // For (31): per vertical grid line, the row of its strongest narrow peak (excess
    // over the pixels `step` rows above and below): the stripe counts, broad arc glow
    // and background do not.
    if (seam_area && r - step >= y0 && r + step <= y1) {
      const std::uint8_t* up = cur - uz(step) * f.stride;
      const std::uint8_t* dn = cur + uz(step) * f.stride;
      for (int k = 0; k < nv; ++k) {
        const int c = gx0 + k * step;
        const std::int32_t e = cur[c] - std::max(up[c], dn[c]);
        if (e > peak_excess[k]) peak_excess[k] = e, peak_row[k] = r;
      }
    }
    row_max_[uz(r)] = vmax;
  }
  if (count == 0) {
    out.status = Status::no_stripe, out.reason = "empty search area";
    return false;
  }
  background_ = static_cast<double>(sum) / static_cast<double>(count);
  out.background = background_;
  // (19): the extent of grid pixels brighter than B + T1.
  const double hit = background_ + cfg_.t1;
  int hx0 = width_, hx1 = -1, hy0 = height_, hy1 = -1;
  for (int c = x0; c <= x1; ++c)
    if (column_max_[uz(c)] > hit) hx0 = std::min(hx0, c), hx1 = c;
  for (int r = y0; r <= y1; ++r)
    if (row_max_[uz(r)] > hit) hy0 = std::min(hy0, r), hy1 = r;
  if (hx1 < 0 || hy1 < 0) {
    out.status = Status::no_stripe, out.reason = "nothing brighter than background + T1";
    return false;
  }
  target_.x0 = std::max(x0, hx0 - step), target_.x1 = std::min(x1, hx1 + step);
  target_.y0 = std::max(y0, hy0 - cfg_.margin_px), target_.y1 = std::min(y1, hy1 + cfg_.margin_px);
  if (seam_area) seam_rows(nv, y0, y1);
  return true;
}

// (31), for a stripe of any slope and against spatter: the grid lines' narrow peaks
// linked into chains from line to line (the stripe is one long ridge; spatter streaks,
// glints and an arc's rim give short or scattered chains). The rows are those of the
// long chains, plus m_w, and at least h_w + m_w either side of their mean row.
void Preprocessor::seam_rows(int lines, int y0, int y1) noexcept {
  constexpr int kSkip = 3;           // grid lines a chain may miss
  constexpr int kMaxChainSlope = 4;  // rows per column: steeper than any joint face seen
  constexpr int kMinChain = 3;       // grid lines
  constexpr int kLongShare = 4;      // a chain of at least 1/kLongShare of the longest is long
  const int step = cfg_.grid_step;
  const std::int32_t* excess = column_peak_excess_.data();
  const std::int32_t* row = column_peak_row_.data();
  const auto on = [&](int k) { return excess[k] > cfg_.t1; };
  const auto links = [&](int a, int b) { return std::abs(row[b] - row[a]) <= kMaxChainSlope * step * (b - a) + step; };
  // Two passes: the longest chain, then the rows of the long ones.
  int longest = 0, lo = y1 + 1, hi = y0 - 1;
  std::int64_t row_sum = 0, points = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const int keep = std::max(kMinChain, longest / kLongShare);
    int first = -1, last = -1, count = 0, clo = 0, chi = 0;
    std::int64_t csum = 0;
    auto close = [&] {
      if (first < 0) return;
      if (pass == 0)
        longest = std::max(longest, count);
      else if (count >= keep)
        lo = std::min(lo, clo), hi = std::max(hi, chi), row_sum += csum, points += count;
    };
    for (int k = 0; k < lines; ++k) {
      if (!on(k)) continue;
      const bool near = last >= 0 && k - last <= kSkip + 1;
      if (near && links(last, k)) {
        ++count, csum += row[k], clo = std::min(clo, row[k]), chi = std::max(chi, row[k]);
      } else if (near) {
        continue;  // a stronger peak off the chain (spatter, a glint) hides the stripe on this line
      } else {
        close();
        first = k, count = 1, csum = row[k], clo = chi = row[k];
      }
      last = k;
    }
    close();
  }
  if (points == 0) return;  // no ridge on the grid: the target area of (19) stands
  const int mean_row = static_cast<int>(row_sum / points);
  const int reach = cfg_.groove_height_px + cfg_.margin_px;
  target_.y0 = std::max(target_.y0, std::min(lo - cfg_.margin_px, mean_row - reach));
  target_.y1 = std::min(target_.y1, std::max(hi + cfg_.margin_px, mean_row + reach));
}

// (21)-(22): per band of columns, 26-level histogram of the sampled columns in the
// target area; T2 is the highest level reached by S1 pixels (cumulated from the
// top) or by S2 pixels in one level.
void Preprocessor::band_thresholds(const common::ImageView& f, const TemporalMinimum& previous,
                                   const RegionOfInterest* roi) noexcept {
  const int off = cfg_.grid_step / 2;
  const int bw = cfg_.band_width;
  const int b0 = target_.x0 / bw, b1 = target_.x1 / bw;
  std::fill(band_histogram_.begin() + b0 * kLevels, band_histogram_.begin() + (b1 + 1) * kLevels, 0);
  const int sample = std::max(1, std::min(cfg_.grid_step, bw / 2));  // at least two sampled columns per band
  const int sx0 = target_.x0 + (off - target_.x0 % sample + sample) % sample;
  // Locals, not members, in the loop: the histogram stores would otherwise force
  // the bounds to be reloaded on every pixel.
  // With the ROI, each band only over the rows its columns search.
  const int bx0 = target_.x0, bx1 = target_.x1, by0 = target_.y0, by1 = target_.y1;
  std::int32_t* hist = band_histogram_.data();
  for (int band = b0; band <= b1; ++band) {
    std::int32_t* hb = hist + band * kLevels;
    int c0 = std::max(sx0, band * bw);
    c0 += (sx0 - c0 % sample + sample) % sample;  // on the sampling grid
    const int ce = std::min(bx1, band * bw + bw - 1);
    int r0 = by0, r1 = by1;
    if (roi) {
      int lo = height_, hi = -1;
      for (int c = std::max(bx0, band * bw); c <= ce; ++c)
        lo = std::min(lo, roi->lo[uz(c)]), hi = std::max(hi, roi->hi[uz(c)]);
      r0 = std::max(r0, lo), r1 = std::min(r1, hi);
    }
    for (int r = r0; r <= r1; ++r) {
      const std::uint8_t* cur = f.data + uz(r) * f.stride;
      const std::uint8_t* pv = previous.row(r);
      if (pv)
        for (int c = c0; c <= ce; c += sample) ++hb[std::min(cur[c], pv[c]) / 10];
      else
        for (int c = c0; c <= ce; c += sample) ++hb[cur[c] / 10];
    }
  }
  const double hit = background_ + cfg_.t1;
  for (int b = b0; b <= b1; ++b) {
    const std::int32_t* hb = band_histogram_.data() + b * kLevels;
    const int cols = std::max(1, std::min((b + 1) * bw - 1, bx1) - std::max(b * bw, bx0) + 1);
    const double sampled = std::max(1.0, static_cast<double>(cols) / sample);
    const double s1 = cfg_.s1_per_column * sampled, s2 = cfg_.s2_per_column * sampled;
    int k = kLevels - 1, top = 0;
    double cum = 0;
    for (; k > 0; --k) {
      if (hb[k] > 0 && top == 0) top = k;
      cum += hb[k];
      if (cum > s1 || hb[k] > s2) break;
    }
    // Never above half-way between background and the band's brightest level, so a
    // dimmer part of the stripe in the band still passes.
    const double t2 = std::min(10.0 * k, background_ + 0.5 * (10.0 * top + 5 - background_));
    band_threshold_[uz(b)] = static_cast<float>(std::max(t2, hit));
  }
}

}  // namespace seamtrack::vision
