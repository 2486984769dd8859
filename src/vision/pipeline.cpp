#include "seamtrack/vision/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include <opencv2/core/mat.hpp>

#include "seamtrack/common/error.hpp"
#include "seamtrack/vision/features.hpp"
#include "seamtrack/vision/stripe.hpp"

namespace seamtrack::vision {

using geometry::Vec2;
using geometry::Vec3;

namespace {
constexpr int kLevels = 26;  // grey levels of 10 (21): 0..25
constexpr std::size_t kMaxCandidates = 64;
constexpr double kChainFraction = 0.1;  // of the longest stripe chain, see chain_filter
constexpr int kCornerWindowArms = 20;   // two_line_score's side length, in second-difference arms
// Below this a fillet "root" is a bend or a glint, not two plates meeting (real frames:
// wrong picks scored 0.02-0.08, the weakest right one, a curved member, 0.18).
constexpr double kMinTwoLineScore = 0.1;
// A scanned V-groove root (no edges found) below this refined confidence is refused
// (real frames: a rounded V 0.41; a flat-bottomed valley with no crisp joint 0.15).
constexpr double kMinScannedRootConfidence = 0.25;
constexpr double kMinStepNoise = 8.0;   // find_step: the smallest offset, in fit residuals ...
constexpr double kMinStepInliers = 3.0;  // ... and in RANSAC inlier widths
constexpr double kStepMaxAngle = 0.05;  // find_step: the two sides' largest angle, rad
inline std::size_t uz(int i) noexcept { return static_cast<std::size_t>(i); }
// The point of a (not vertical) line at image column u.
inline Vec2 on_line(const Line2& l, double u) noexcept {
  return Vec2(u, l.point.y() + (u - l.point.x()) * l.dir.y() / l.dir.x());
}
}  // namespace

struct Pipeline::Corner {
  double u = 0;                  // coarse position along u (the split between segments)
  Vec2 uv = Vec2::Zero();        // coarse, then refined
  double confidence = 0;
  bool refined = false;
};

ImageView view_of(const cv::Mat& m) noexcept {
  if (m.empty() || m.type() != CV_8UC1 || m.dims != 2) return {};
  return {m.ptr<std::uint8_t>(0), m.cols, m.rows, m.step[0]};
}

Pipeline::Pipeline(const config::VisionConfig& vision, const config::SensorConfig& sensor)
    : cfg_(vision), sensor_(sensor.model()), width_(sensor.width), height_(sensor.height) {
  if (cfg_.method == VisionMethod::geometric_centre &&
      !(cfg_.joint == JointType::v_groove || cfg_.joint == JointType::multi_pass))
    throw Error("vision: the geometric-centre method (§5) handles v-groove and multi-pass joints only, not " +
                std::string(config::to_string(cfg_.joint)));
  if (cfg_.method == VisionMethod::second_difference && cfg_.joint == JointType::multi_pass)
    throw Error("vision: multi-pass joints need the geometric-centre method (§5.2): use it or auto");
  const auto w = uz(width_), h = uz(height_);
  prev_.assign(w * h, 0);
  roi_lo_.assign(w, 0);
  roi_hi_.assign(w, 0);
  row_profile_.assign(h, 0);
  row_max_.assign(h, 0);
  col_max_.assign(w, 0);
  const std::size_t bands = w / uz(cfg_.preprocess.band_width) + 1;
  band_threshold_.assign(bands, 0);
  histogram_.assign(bands * kLevels, 0);
  column_.assign(h, 0);
  current_.assign(h, 0);
  smooth_.assign(h, 0);
  radius_ = gaussian_kernel(cfg_.preprocess.smooth_sigma, taps_);
  for (auto* v : {&px_, &py_, &mx_, &my_, &hx_, &hy_, &fy_, &dev_, &d2_, &tx_, &ty_, &work_}) v->assign(w, 0);
  cols_.assign(w, 0);
  turning_.assign(kMaxCandidates, 0);
  mask_.assign(w, 0);
  candidates_.assign(kMaxCandidates, {});
  // Hough q range: deviations after the Hotelling transform stay within the image diagonal.
  const double diag = std::hypot(width_, height_);
  hough_.assign(uz(cfg_.features.hough_slope_steps) *
                    uz(hough_q_bins(-diag / 2, diag / 2, cfg_.features.hough_slope_max, diag / 2,
                                    cfg_.features.hough_bin_px)),
                0);
  use_min_ = cfg_.preprocess.temporal_min;
}

FrameResult Pipeline::make_result() const {
  FrameResult r;
  r.centre.resize(width_);
  return r;
}

void Pipeline::reset() noexcept {
  prev_y0_ = 0, prev_y1_ = -1;
  roi_valid_ = false;
  track_count_ = 0;
  rejections_ = 0;
}

const std::uint8_t* Pipeline::prev_row(int row) const noexcept {
  return use_min_ && row >= prev_y0_ && row <= prev_y1_ ? prev_.data() + uz(row) * uz(width_) : nullptr;
}

void Pipeline::gather_column(const ImageView& f, int col, int lo, int hi) noexcept {
  const std::uint8_t* p = f.data + uz(lo) * f.stride + uz(col);
  std::uint8_t* out = column_.data();
  std::uint8_t* cur = current_.data();
  // Rows with a previous frame take the temporal minimum (20); the others are copied.
  const int m0 = use_min_ ? std::max(lo, prev_y0_) : hi + 1, m1 = use_min_ ? std::min(hi, prev_y1_) : hi;
  int r = lo;
  for (; r <= hi && r < m0; ++r, p += f.stride) *out++ = *cur++ = *p;
  if (r <= m1) {
    const std::uint8_t* q = prev_.data() + uz(r) * uz(width_) + uz(col);
    for (; r <= m1; ++r, p += f.stride, q += width_) *cur++ = *p, *out++ = std::min(*p, *q);
  }
  for (; r <= hi; ++r, p += f.stride) *out++ = *cur++ = *p;
}

std::uint8_t Pipeline::pixel(const ImageView& f, int row, int col) const noexcept {
  const std::uint8_t g = f.at(row, col);
  if (!use_min_ || row < prev_y0_ || row > prev_y1_) return g;
  return std::min(g, prev_[uz(row) * uz(width_) + uz(col)]);
}

void Pipeline::process(const cv::Mat& frame, FrameResult& out) noexcept { process(view_of(frame), out); }

void Pipeline::process(const ImageView& f, FrameResult& out) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  out.feature_count = 0;
  out.gate_jump_px = 0;
  out.roi_used = out.roi_fallback = false;
  if (!f.data || f.width != width_ || f.height != height_ || f.stride < uz(f.width) ||
      out.centre.state.size() != uz(width_)) {
    out.status = Status::bad_frame;
    out.reason = !f.data ? "not an 8-bit single-channel image"
                         : (out.centre.state.size() != uz(width_) ? "result not made by this pipeline"
                                                                  : "image size differs from the configured sensor");
    out.has_main_line = false;
    out.time_us = 0;
    return;
  }
  const bool roi = cfg_.roi.enabled && roi_valid_;
  // Under arc light a frame without a previous one to take the minimum (20) with can
  // hold spatter or glow where the stripe should be: nothing to vet it against.
  const bool vetted = !cfg_.preprocess.arc_light || prev_y1_ >= prev_y0_;
  out.stage_us = {};
  run(f, roi, out);
  if (roi && (out.status == Status::no_stripe || out.status == Status::no_features)) {
    run(f, false, out);  // the ROI lost the stripe: search the whole frame
    out.roi_fallback = true;
  }
  out.roi_used = roi;
  if (out.status == Status::ok && !vetted) {
    out.status = Status::unvetted;
    out.reason = "arc light and no previous frame for the temporal minimum (first frame after reset)";
    out.feature_count = 0;
  } else if (out.status == Status::ok) {
    gate(out);
  }
  update_roi(out);
  remember_frame(f);
  out.time_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

void Pipeline::run(const ImageView& f, bool use_roi, FrameResult& out) noexcept {
  out.status = Status::ok;
  out.reason = "";
  out.feature_count = 0;
  out.has_main_line = false;
  out.gap_mm = out.mismatch_mm = out.area_mm2 = kNaN;
  out.joint = cfg_.joint;
  using clock = std::chrono::steady_clock;
  auto t = clock::now();
  auto lap = [&](int stage) {
    const auto now = clock::now();
    out.stage_us[stage] += std::chrono::duration<double, std::micro>(now - t).count();
    t = now;
  };
  const bool pre = preprocess(f, use_roi, out);
  lap(0);
  if (!pre) return;
  const bool centre = extract_centre(f, use_roi, out);
  lap(1);
  if (!centre) return;
  struct Lap {  // features, on every return path
    decltype(lap)& l;
    ~Lap() { l(2); }
  } feature_lap{lap};
  VisionMethod m = cfg_.method;
  if (m == VisionMethod::automatic)
    m = cfg_.joint == JointType::multi_pass ? VisionMethod::geometric_centre : VisionMethod::second_difference;
  out.method = m;
  if (features(f, m, out)) return;
  // auto: a V-groove the corner method could not read may still have a clear groove area.
  if (cfg_.method == VisionMethod::automatic && cfg_.joint == JointType::v_groove &&
      m == VisionMethod::second_difference) {
    const Status s = out.status;
    const char* r = out.reason;
    out.status = Status::ok;
    out.method = VisionMethod::geometric_centre;
    if (features(f, VisionMethod::geometric_centre, out)) return;
    out.status = s, out.reason = r, out.method = m;
  }
}

// §4.1: background (18), target area (19), seam area (31) and the band thresholds (21)-(22).
bool Pipeline::preprocess(const ImageView& f, bool use_roi, FrameResult& out) noexcept {
  const auto& pc = cfg_.preprocess;
  const int step = pc.grid_step, off = step / 2;
  const int x0 = use_roi ? roi_x0_ : 0, x1 = use_roi ? roi_x1_ : width_ - 1;
  const int y0 = use_roi ? roi_y0_ : 0, y1 = use_roi ? roi_y1_ : height_ - 1;
  const int gx0 = x0 + (off - x0 % step + step) % step;  // first grid column >= x0
  // One pass over the grid lines: the sum for (18), per row the maximum and the
  // sum of its vertical-line pixels (for (19) and (31)), per column the maximum.
  std::uint64_t sum = 0, count = 0;
  std::fill(col_max_.begin() + x0, col_max_.begin() + x1 + 1, std::uint8_t{0});
  const int nv = gx0 <= x1 ? (x1 - gx0) / step + 1 : 0;
  for (int r = y0; r <= y1; ++r) {
    const std::uint8_t* cur = f.data + uz(r) * f.stride;
    const std::uint8_t* pv = prev_row(r);
    std::uint32_t vs = 0;
    std::uint8_t vmax = 0;
    std::uint8_t* cm = col_max_.data();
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
    // Row intensity for (31), as narrow-peak excess over the pixels `step` rows
    // above and below: the stripe counts, broad arc glow and background do not.
    std::int32_t peak_sum = 0;
    if (!use_roi && pc.seam_area && r - step >= y0 && r + step <= y1) {  // the ROI is tighter than (31)
      const std::uint8_t* up = cur - uz(step) * f.stride;
      const std::uint8_t* dn = cur + uz(step) * f.stride;
      for (int c = gx0; c <= x1; c += step) peak_sum += std::max(0, cur[c] - std::max(up[c], dn[c]));
    }
    row_profile_[uz(r)] = peak_sum;
    row_max_[uz(r)] = vmax;
  }
  if (count == 0) {
    out.status = Status::no_stripe, out.reason = "empty search area";
    return false;
  }
  background_ = static_cast<double>(sum) / static_cast<double>(count);
  out.background = background_;
  // (19): the extent of grid pixels brighter than B + T1.
  const double hit = background_ + pc.t1;
  int hx0 = width_, hx1 = -1, hy0 = height_, hy1 = -1;
  for (int c = x0; c <= x1; ++c)
    if (col_max_[uz(c)] > hit) hx0 = std::min(hx0, c), hx1 = c;
  for (int r = y0; r <= y1; ++r)
    if (row_max_[uz(r)] > hit) hy0 = std::min(hy0, r), hy1 = r;
  if (hx1 < 0 || hy1 < 0) {
    out.status = Status::no_stripe, out.reason = "nothing brighter than background + T1";
    return false;
  }
  box_x0_ = std::max(x0, hx0 - step), box_x1_ = std::min(x1, hx1 + step);
  box_y0_ = std::max(y0, hy0 - pc.margin_px), box_y1_ = std::min(y1, hy1 + pc.margin_px);
  if (pc.seam_area && !use_roi) {
    // (31): the main peak of row intensity is near the stripe's main vector.
    int yp = y0;
    double best = -1;
    for (int r = y0; r <= y1; ++r) {
      const double s = row_profile_[uz(r)] + (r > y0 ? row_profile_[uz(r - 1)] : 0) +
                       (r < y1 ? row_profile_[uz(r + 1)] : 0);
      if (s > best) best = s, yp = r;
    }
    box_y0_ = std::max(box_y0_, yp - pc.groove_height_px - pc.margin_px);
    box_y1_ = std::min(box_y1_, yp + pc.groove_height_px + pc.margin_px);
  }
  out.search_x0 = box_x0_, out.search_x1 = box_x1_, out.search_y0 = box_y0_, out.search_y1 = box_y1_;
  // (21)-(22): per band of columns, 26-level histogram of the sampled columns in the
  // target area; T2 is the highest level reached by S1 pixels (cumulated from the
  // top) or by S2 pixels in one level.
  const int bw = pc.band_width;
  const int b0 = box_x0_ / bw, b1 = box_x1_ / bw;
  std::fill(histogram_.begin() + b0 * kLevels, histogram_.begin() + (b1 + 1) * kLevels, 0);
  const int sample = std::max(1, std::min(step, bw / 2));  // at least two sampled columns per band
  const int sx0 = box_x0_ + (off - box_x0_ % sample + sample) % sample;
  // Locals, not members, in the loop: the histogram stores would otherwise force
  // the bounds to be reloaded on every pixel.
  // With the ROI, each band only over the rows its columns search.
  const int bx1 = box_x1_;
  std::int32_t* hist = histogram_.data();
  for (int band = b0; band <= b1; ++band) {
    std::int32_t* hb = hist + band * kLevels;
    int c0 = std::max(sx0, band * bw);
    c0 += (sx0 - c0 % sample + sample) % sample;  // on the sampling grid
    const int ce = std::min(bx1, band * bw + bw - 1);
    int r0 = box_y0_, r1 = box_y1_;
    if (use_roi) {
      int lo = height_, hi = -1;
      for (int c = std::max(box_x0_, band * bw); c <= ce; ++c) lo = std::min(lo, roi_lo_[uz(c)]), hi = std::max(hi, roi_hi_[uz(c)]);
      r0 = std::max(r0, lo), r1 = std::min(r1, hi);
    }
    for (int r = r0; r <= r1; ++r) {
      const std::uint8_t* cur = f.data + uz(r) * f.stride;
      const std::uint8_t* pv = prev_row(r);
      if (pv)
        for (int c = c0; c <= ce; c += sample) ++hb[std::min(cur[c], pv[c]) / 10];
      else
        for (int c = c0; c <= ce; c += sample) ++hb[cur[c] / 10];
    }
  }
  for (int b = b0; b <= b1; ++b) {
    const std::int32_t* hb = histogram_.data() + b * kLevels;
    const int cols = std::max(1, std::min((b + 1) * bw - 1, box_x1_) - std::max(b * bw, box_x0_) + 1);
    const double sampled = std::max(1.0, static_cast<double>(cols) / sample);
    const double s1 = pc.s1_per_column * sampled, s2 = pc.s2_per_column * sampled;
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
  return true;
}

// §5.1.2 per column, plus the sub-pixel centre and the §4.2 edges.
bool Pipeline::extract_centre(const ImageView& f, bool use_roi, FrameResult& out) noexcept {
  auto& cl = out.centre;
  const auto& sc = cfg_.stripe;
  std::fill(cl.state.begin(), cl.state.end(), CentreState::none);
  cl.first = box_x0_, cl.last = box_x1_;
  int measured = 0;
  for (int c = box_x0_; c <= box_x1_; ++c) {
    int lo = box_y0_, hi = box_y1_;
    if (use_roi) lo = std::max(lo, roi_lo_[uz(c)]), hi = std::min(hi, roi_hi_[uz(c)]);
    if (hi - lo < 2) continue;
    measured += measure_column(f, c, lo, hi, -1, cl);
  }
  const int need = std::max(sc.min_valid_columns,
                            static_cast<int>(sc.min_valid_fraction * (box_x1_ - box_x0_ + 1)));
  if (measured < need) {
    out.status = Status::no_stripe, out.reason = "too few columns with a stripe peak";
    return false;
  }
  neighbour_criterion(cl, sc.neighbour_window, sc.neighbour_max_jump_px);
  chain_filter(cl, sc.neighbour_max_jump_px, cfg_.features.min_segment_points, kChainFraction, cfg_.features.max_gap_px);
  refill_holes(f, cl);
  if (sc.steger) steger_refine(f, cl);
  interpolate_gaps(cl, sc.max_interpolation_gap_px);
  // Point arrays: measured centres for fits; centre and middle line incl. interpolation.
  n_points_ = n_mid_ = 0;
  for (int c = cl.first; c <= cl.last; ++c) {
    const auto ci = uz(c);
    if (cl.state[ci] == CentreState::measured) {
      px_[n_points_] = cl.u[ci], py_[n_points_] = cl.v[ci], ++n_points_;
    }
    if (cl.state[ci] == CentreState::measured || cl.state[ci] == CentreState::interpolated) {
      cols_[n_mid_] = c;
      mx_[n_mid_] = c;
      my_[n_mid_] = 0.5 * (cl.upper[ci] + cl.lower[ci]);
      tx_[n_mid_] = cl.u[ci], ty_[n_mid_] = cl.v[ci];
      ++n_mid_;
    }
  }
  if (static_cast<int>(n_points_) < need) {
    out.status = Status::no_stripe, out.reason = "too few consistent stripe columns";
    return false;
  }
  return true;
}

// The main peak of column `col` in rows [lo, hi] into the centre line; with
// near >= 0 only when its centre is within neighbour_max_jump_px of row `near`.
bool Pipeline::measure_column(const ImageView& f, int col, int lo, int hi, float near, CentreLine& cl) noexcept {
  const auto& sc = cfg_.stripe;
  const int n = hi - lo + 1;
  gather_column(f, col, lo, hi);
  const ColumnPeak pk =
      find_column_peak({column_.data(), uz(n)}, {current_.data(), uz(n)}, band_threshold_[uz(col / cfg_.preprocess.band_width)],
                       static_cast<float>(background_),
                       static_cast<float>(sc.centre == config::StripeCentre::crossings ? sc.crossing_level : sc.centroid_level),
                       sc.max_width_px, {taps_, uz(2 * radius_ + 1)}, radius_, {smooth_.data(), uz(n)},
                       sc.centre == config::StripeCentre::crossings ? CentreMode::crossings : CentreMode::centroid,
                       static_cast<float>(sc.skew));
  if (!pk.found || (near >= 0 && std::abs(static_cast<float>(lo) + pk.centre - near) > sc.neighbour_max_jump_px)) return false;
  const auto ci = uz(col);
  cl.u[ci] = static_cast<float>(col);
  cl.v[ci] = static_cast<float>(lo) + pk.centre;
  cl.upper[ci] = static_cast<float>(lo) + pk.upper;
  cl.lower[ci] = static_cast<float>(lo) + pk.lower;
  cl.amplitude[ci] = pk.amplitude;
  cl.state[ci] = CentreState::measured;
  return true;
}

// A hole in the stripe whose columns' main peak was something brighter (spatter,
// a glint) that the chain filter rejected: look again in a narrow window on the line
// between the hole's ends. A real gap (a butt joint's) stays dark there.
void Pipeline::refill_holes(const ImageView& f, CentreLine& cl) noexcept {
  constexpr int kMaxHole = 64, kHalfWindow = 5;
  int prev = -1;
  for (int c = cl.first; c <= cl.last; ++c) {
    if (cl.state[uz(c)] != CentreState::measured) continue;
    const int hole = c - prev - 1;
    bool rejected = false;
    for (int k = prev + 1; prev >= 0 && k < c && !rejected; ++k) rejected = cl.state[uz(k)] == CentreState::rejected;
    if (prev >= 0 && hole > 0 && hole <= kMaxHole && rejected) {
      const float va = cl.v[uz(prev)], vb = cl.v[uz(c)];
      for (int k = prev + 1; k < c; ++k) {
        const float v = va + (vb - va) * static_cast<float>(k - prev) / static_cast<float>(c - prev);
        const int lo = std::max(0, static_cast<int>(v) - kHalfWindow), hi = std::min(height_ - 1, static_cast<int>(v) + 1 + kHalfWindow);
        measure_column(f, k, lo, hi, v, cl);
      }
    }
    prev = c;
  }
}

// Where the stripe is wide (speckle, defocus) or steep, a column cut is a poor
// cross-section: Steger's ridge point, along the stripe's normal, replaces the centroid.
void Pipeline::steger_refine(const ImageView& f, CentreLine& cl) const noexcept {
  const auto& sc = cfg_.stripe;
  for (int c = cl.first + 2; c <= cl.last - 2; ++c) {
    const auto ci = uz(c);
    if (cl.state[ci] != CentreState::measured) continue;
    const auto a = uz(c - 2), b = uz(c + 2);
    const bool slope_known = cl.state[a] == CentreState::measured && cl.state[b] == CentreState::measured;
    const double slope = slope_known ? std::abs(cl.v[b] - cl.v[a]) / 4.0 : 0.0;
    const double width = cl.lower[ci] - cl.upper[ci];
    if (width <= sc.steger_wide_px && slope <= sc.steger_steep_slope) continue;
    const double sigma = std::clamp(width / (2 * std::sqrt(3.0)) / std::sqrt(1 + slope * slope), 1.0, 5.0);
    RidgePoint rp;
    if (!steger_point(f.data, f.stride, width_, height_, static_cast<int>(std::lround(cl.v[ci])), c, sigma, rp))
      continue;
    if (std::hypot(rp.u - c, rp.v - cl.v[ci]) > 1.5) continue;  // not this stripe's ridge
    cl.u[ci] = static_cast<float>(rp.u);
    cl.v[ci] = static_cast<float>(rp.v);
  }
}

// Hotelling (23)-(25), then the Hough main line (28) in the transformed frame,
// then a least-squares refit on the points near it, in image coordinates.
bool Pipeline::main_line(std::size_t n, const double* x, const double* y, Line2& line) noexcept {
  const auto& fc = cfg_.features;
  const Hotelling h = hotelling({x, n}, {y, n});
  const std::size_t stride = (n + 127) / 128;  // Hough cost bound: at most 128 points
  std::size_t m = 0;
  double xmax = 0, ymin = 0, ymax = 0;
  for (std::size_t i = 0; i < n; i += stride, ++m) {
    const Vec2 p = h.forward({x[i], y[i]});
    hx_[m] = p.x(), hy_[m] = p.y();
    xmax = std::max(xmax, std::abs(p.x())), ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
  }
  // The q range this profile can reach (the accumulator is sized for the worst case).
  const double q_min = ymin - fc.hough_slope_max * xmax - fc.hough_bin_px;
  const int q_bins = std::min(hough_q_bins(ymin, ymax, fc.hough_slope_max, xmax, fc.hough_bin_px) + 2,
                              static_cast<int>(hough_.size() / uz(fc.hough_slope_steps)));
  const HoughLine hl = hough_main_line({hx_.data(), m}, {hy_.data(), m}, fc.hough_slope_max, fc.hough_slope_steps,
                                       fc.hough_bin_px, q_min, q_bins, hough_);
  if (hl.votes < 2) return false;
  Line2 coarse;
  coarse.point = h.inverse({0, hl.q});
  coarse.dir = h.v.transpose() * Vec2(1, hl.p).normalized();
  if (coarse.dir.x() < 0) coarse.dir = -coarse.dir;
  for (std::size_t i = 0; i < n; ++i)
    mask_[i] = std::abs(coarse.distance({x[i], y[i]})) <= fc.main_line_tolerance_px;
  auto refit = fit_line({x, n}, {y, n}, {mask_.data(), n});
  line = refit ? *refit : coarse;
  if (line.dir.x() < 0) line.dir = -line.dir;
  return true;
}

// §4.2 on the middle line: TS filter, main line, rotation, second difference,
// turning points, reverse transform.
bool Pipeline::second_difference_corners(FrameResult& out) noexcept {
  const auto& fc = cfg_.features;
  const std::size_t n = n_mid_;
  if (!main_line(n, mx_.data(), my_.data(), main_)) return false;
  const Hotelling h = hotelling({mx_.data(), n}, {my_.data(), n});
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = h.forward({mx_[i], my_[i]});
    hx_[i] = p.x(), hy_[i] = p.y();
  }
  ts_fuzzy_filter({hy_.data(), n}, {fy_.data(), n});
  // (29): deviation from the main line in its own (rotated) frame; the main line
  // found on the middle line, mapped back to the Hotelling frame.
  const Vec2 lp = h.forward(main_.point);
  const Vec2 ld = h.v * main_.dir;
  const Vec2 nrm(-ld.y(), ld.x());
  for (std::size_t i = 0; i < n; ++i) dev_[i] = nrm.dot(Vec2(hx_[i], fy_[i]) - lp);
  second_difference({dev_.data(), n}, fc.d2_step_px, {d2_.data(), n});
  // Threshold: the configured minimum, or well above the second difference's own
  // noise (speckle), whichever is larger. MAD is robust to the corners themselves.
  for (std::size_t i = 0; i < n; ++i) work_[i] = std::abs(d2_[i]);
  std::nth_element(work_.begin(), work_.begin() + static_cast<std::ptrdiff_t>(n / 2), work_.begin() + static_cast<std::ptrdiff_t>(n));
  const double noise = 1.4826 * work_[n / 2];
  const double d2_min = std::max(fc.d2_min_px, fc.d2_noise_factor * noise);
  const std::size_t m = turning_points({d2_.data(), n}, fc.d2_step_px, d2_min, turning_);
  // The groove side: where the profile departs furthest from the main line.
  double dmax = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(dev_[i]) > std::abs(dmax)) dmax = dev_[i];
  // dev_ is measured along the Hotelling-frame normal; express the sign in image terms.
  const Vec2 img_nrm = h.v.transpose() * nrm;
  groove_sign_ = (dmax >= 0 ? 1.0 : -1.0) * (img_nrm.dot(main_.normal()) >= 0 ? 1.0 : -1.0);
  n_candidates_ = 0;
  for (std::size_t j = 0; j < m && n_candidates_ < kMaxCandidates; ++j) {
    const auto k = uz(turning_[j]);
    Candidate& cd = candidates_[n_candidates_++];
    cd.index = turning_[j];
    cd.uv = h.inverse({hx_[k], fy_[k]});  // (30)
    cd.d2 = d2_[k] * (img_nrm.dot(main_.normal()) >= 0 ? 1.0 : -1.0);
    cd.dev = main_.distance(cd.uv);
  }
  out.main_line = main_;
  out.has_main_line = true;
  return true;
}

bool Pipeline::geometric_centre_corners(FrameResult& out) noexcept {
  const auto& fc = cfg_.features;
  const std::size_t n = n_mid_;
  hanning_filter({ty_.data(), n}, fc.hanning_window, {fy_.data(), n});
  if (!main_line(n, tx_.data(), fy_.data(), main_)) return false;
  for (std::size_t i = 0; i < n; ++i)
    dev_[i] = main_.point.y() + (tx_[i] - main_.point.x()) * main_.dir.y() / main_.dir.x();
  const GrooveShape g = geometric_centre({tx_.data(), n}, {fy_.data(), n}, {dev_.data(), n}, fc.border_px,
                                         std::max(2, fc.hanning_window));
  out.main_line = main_;
  out.has_main_line = true;
  if (!g.found) return false;
  auto on_profile = [&](double u) {
    std::size_t i = 0;
    while (i + 2 < n && tx_[i + 1] < u) ++i;
    const double t = std::clamp((u - tx_[i]) / std::max(1e-9, tx_[i + 1] - tx_[i]), 0.0, 1.0);
    return Vec2(u, fy_[i] + t * (fy_[i + 1] - fy_[i]));
  };
  n_candidates_ = 4;
  candidates_[0] = {0, on_profile(g.b1), 0, 0};
  candidates_[1] = {g.bottom, Vec2(tx_[uz(g.bottom)], fy_[uz(g.bottom)]), 0, 0};
  candidates_[2] = {0, on_profile(g.b2), 0, 0};
  candidates_[3] = {0, main_.foot({g.fu, g.fv}), 0, 0};  // the gravity centre's foot on the main vector
  groove_sign_ = main_.distance(candidates_[1].uv) >= 0 ? 1.0 : -1.0;
  return true;
}

bool Pipeline::features(const ImageView& f, VisionMethod method, FrameResult& out) noexcept {
  const bool ok = method == VisionMethod::geometric_centre ? geometric_centre_corners(out)
                                                           : second_difference_corners(out);
  if (!ok) {
    out.status = Status::no_features;
    out.reason = method == VisionMethod::geometric_centre ? "no groove deeper than the border threshold"
                                                          : "no main line in the stripe";
    return false;
  }
  if (!assemble(f, method, out)) return false;
  return triangulate(out);
}

// Splits the measured centre points at the corners, fits each piece (RANSAC,
// then least squares) and moves each corner to the intersection of its two lines.
bool Pipeline::refine_corners(Corner* corners, int count, Line2* lines) noexcept {
  const auto& fc = cfg_.features;
  const double excl = fc.corner_exclusion_px;
  const double max_shift = 4.0 * (excl + fc.d2_step_px) + 2.0;
  double inlier_ratio[5] = {};
  Vec2 coarse[4];
  for (int j = 0; j < count; ++j) coarse[j] = corners[j].uv;
  // Twice: the second pass splits the points at the refined corners, so a coarse
  // corner a few pixels off (filtering rounds corners) does not bend the fits.
  for (int pass = 0; pass < 2; ++pass) {
    for (int s = 0; s <= count; ++s) {
      const double lo = s == 0 ? -1e9 : corners[s - 1].u + excl;
      const double hi = s == count ? 1e9 : corners[s].u - excl;
      std::size_t m = 0;
      for (std::size_t i = 0; i < n_points_; ++i)
        if (px_[i] > lo && px_[i] < hi) hx_[m] = px_[i], hy_[m] = py_[i], ++m;
      if (static_cast<int>(m) < fc.min_segment_points) return false;
      auto l = ransac_line({hx_.data(), m}, {hy_.data(), m}, fc.ransac_inlier_px, fc.ransac_iterations,
                           {mask_.data(), m});
      if (!l) return false;
      lines[s] = *l;
      inlier_ratio[s] = static_cast<double>(l->inliers) / static_cast<double>(m);
    }
    for (int j = 0; j < count; ++j) {
      auto x = intersect(lines[j], lines[j + 1], std::sin(0.03));
      corners[j].refined = x && (*x - coarse[j]).norm() <= max_shift &&
                           (j == 0 || x->x() > corners[j - 1].u) && (j + 1 == count || x->x() < corners[j + 1].u);
      corners[j].uv = corners[j].refined ? *x : coarse[j];
      corners[j].u = corners[j].uv.x();
    }
  }
  for (int j = 0; j < count; ++j) {
    const Line2& a = lines[j];
    const Line2& b = lines[j + 1];
    const double q_fit = 1.0 / (1.0 + (a.rms + b.rms) / fc.ransac_inlier_px);
    const double q_angle = std::min(1.0, angle_between(a, b) / 0.15);
    const double q_inl = std::min(inlier_ratio[j], inlier_ratio[j + 1]);
    corners[j].confidence = q_fit * q_angle * q_inl * (corners[j].refined ? 1.0 : 0.5);
  }
  return true;
}

// How well two straight lines, one on each side of u over a window matched to the
// second difference's scale, explain the measured centres: corner angle times the
// sides' coverage (holes and the stripe's ends count against it) over the fit residuals.
double Pipeline::two_line_score(double u, Line2* sides) const noexcept {
  const auto& fc = cfg_.features;
  const double w = kCornerWindowArms * fc.d2_step_px, excl = fc.corner_exclusion_px;
  const double* b = px_.data();
  const double* e = b + n_points_;
  Line2 side[2];
  double coverage = 1;
  for (int s = 0; s < 2; ++s) {
    const double lo = s == 0 ? u - w : u + excl, hi = s == 0 ? u - excl : u + w;
    const auto i0 = static_cast<std::size_t>(std::lower_bound(b, e, lo) - b);
    const auto i1 = static_cast<std::size_t>(std::upper_bound(b, e, hi) - b);
    if (i1 <= i0 || static_cast<int>(i1 - i0) < fc.min_segment_points) return 0;
    auto l = fit_line({px_.data() + i0, i1 - i0}, {py_.data() + i0, i1 - i0});
    if (!l) return 0;
    side[s] = *l;
    coverage = std::min(coverage, static_cast<double>(i1 - i0) / (w - excl));
  }
  if (sides) sides[0] = side[0], sides[1] = side[1];
  const double q_angle = std::min(1.0, angle_between(side[0], side[1]) / 0.15);
  return q_angle * coverage / (1.0 + (side[0].rms + side[1].rms) / fc.ransac_inlier_px);
}

// A groove root the turning points miss (a rounded bottom is no turning point at the
// second difference's arm): every centre point scored by two_line_score, kept where
// the two sides meet in a valley, i.e. their corner lies farther from the camera than
// the sides' far ends. Returns the best point's index, or -1.
int Pipeline::scan_groove_root() const noexcept {
  const double w = kCornerWindowArms * cfg_.features.d2_step_px;
  // Coarse: the settling in assemble() moves the split to the corner anyway.
  const std::size_t stride = static_cast<std::size_t>(std::max(1, cfg_.features.d2_step_px / 2));
  int best_i = -1;
  double best = kMinTwoLineScore;
  for (std::size_t i = 0; i < n_points_; i += stride) {
    Line2 side[2];
    const double score = two_line_score(px_[i], side);
    if (score <= best) continue;
    const auto x = intersect(side[0], side[1], std::sin(0.03));
    if (!x) continue;
    const auto c = sensor_.pixel_to_camera(*x), a = sensor_.pixel_to_camera(on_line(side[0], px_[i] - w)),
               b = sensor_.pixel_to_camera(on_line(side[1], px_[i] + w));
    if (!c || !a || !b || c.point.norm() <= 0.5 * (a.point + b.point).norm()) continue;
    best = score, best_i = static_cast<int>(i);
  }
  return best_i;
}

// A step in an otherwise straight stripe, too small for the corner pair (a thin
// sheet's lap): the split between consecutive points where a straight line on each
// side, over two_line_score's window, leaves the largest offset across it, when that
// offset is well above both fits' residuals and the sides are nearly parallel.
bool Pipeline::find_step(int& left_end, int& right_start) const noexcept {
  const auto& fc = cfg_.features;
  const double w = kCornerWindowArms * fc.d2_step_px;
  const double min_step = kMinStepInliers * fc.ransac_inlier_px;
  const double* b = px_.data();
  const double* e = b + n_points_;
  double best = 0;
  int evaluated = 0;
  left_end = right_start = -1;
  // A wide stripe's centre crosses a step over a few columns: the jump is taken over
  // `s` points each side, and those points are left out of the fits.
  const auto s = static_cast<std::size_t>(std::max(1, fc.corner_exclusion_px));
  for (std::size_t i = s + 1; i + s < n_points_ && evaluated < static_cast<int>(kMaxCandidates); ++i) {
    if (std::abs(py_[i + s - 1] - py_[i - 1 - s]) < 0.5 * min_step) continue;  // cheap pre-test of the jump
    if (std::abs(py_[i + s - 1] - py_[i - 1 - s]) < std::abs(py_[i + s] - py_[i - s])) continue;  // not its middle
    ++evaluated;
    const auto i0 = static_cast<std::size_t>(std::lower_bound(b, e, px_[i - 1] - w) - b);
    const auto i1 = static_cast<std::size_t>(std::upper_bound(b, e, px_[i] + w) - b);
    if (static_cast<int>(i - s - i0) < fc.min_segment_points || static_cast<int>(i1 - i - s) < fc.min_segment_points)
      continue;
    const auto l = fit_line({px_.data() + i0, i - s - i0}, {py_.data() + i0, i - s - i0});
    const auto r = fit_line({px_.data() + i + s, i1 - i - s}, {py_.data() + i + s, i1 - i - s});
    if (!l || !r || angle_between(*l, *r) > kStepMaxAngle) continue;
    const Vec2 mid(0.5 * (px_[i - 1] + px_[i]), 0.5 * (py_[i - 1] + py_[i]));
    const double offset = std::abs(l->distance(r->foot(mid)));
    const double noise = std::max({l->rms, r->rms, 0.1});
    if (offset < min_step || offset < kMinStepNoise * noise) continue;
    if (offset / noise > best) best = offset / noise, left_end = static_cast<int>(i - 1), right_start = static_cast<int>(i);
  }
  return left_end >= 0;
}

bool Pipeline::find_break(bool holes_only, int& left_end, int& right_start) const noexcept {
  // The widest hole between consecutive measured points, or the largest jump across one.
  const auto& fc = cfg_.features;
  double best = 0;
  left_end = right_start = -1;
  for (std::size_t i = 1; i < n_points_; ++i) {
    const double du = px_[i] - px_[i - 1], dv = std::abs(py_[i] - py_[i - 1]);
    // A butt joint's gap is a hole; a jump without one is a step (lap), not a gap.
    const double jump = holes_only ? 0.0 : (dv >= 3 * cfg_.stripe.neighbour_max_jump_px ? dv : 0);
    const double score = du - 1 >= fc.min_gap_px ? du : jump;
    if (score > best) best = score, left_end = static_cast<int>(i - 1), right_start = static_cast<int>(i);
  }
  if (left_end < fc.min_segment_points - 1 || static_cast<int>(n_points_) - right_start < fc.min_segment_points)
    return false;
  return best > 0;
}

// Sub-pixel end of a stripe segment along u: where the stripe's brightness on the
// segment's line falls to half the segment's typical peak.
double Pipeline::segment_end(const ImageView& f, const Line2& line, int from_col, int dir,
                             double background) const noexcept {
  auto amp = [&](int c) {
    if (c < 0 || c >= width_) return 0.0;
    const double v = line.point.y() + (c - line.point.x()) * line.dir.y() / line.dir.x();
    const int r0 = static_cast<int>(std::lround(v));
    double best = 0;
    for (int r = std::max(0, r0 - 2); r <= std::min(height_ - 1, r0 + 2); ++r)
      best = std::max(best, f.at(r, c) - background);  // the current frame: (20) erodes a moving end
    return best;
  };
  double ref[9];
  int k = 0;
  for (int j = 1; j <= 9; ++j) ref[k++] = amp(from_col - dir * j);
  std::nth_element(ref, ref + 4, ref + 9);
  const double half = 0.5 * ref[4];
  double prev = amp(from_col);
  int c = from_col;
  if (prev < half) {  // the last measured column is already dim: look back
    while (std::abs(c - from_col) < 8 && amp(c - dir) < half) c -= dir;
    prev = amp(c - dir);
    c -= dir;
  }
  for (int j = 0; j < 16; ++j) {
    const double next = amp(c + dir);
    if (next < half) return c + dir * (prev - half) / std::max(1e-9, prev - next);
    prev = next;
    c += dir;
  }
  return c;
}

bool Pipeline::assemble(const ImageView& f, VisionMethod method, FrameResult& out) noexcept {
  const auto& fc = cfg_.features;
  auto fail = [&](const char* why) {
    out.status = Status::no_features;
    out.reason = why;
    return false;
  };
  auto add = [&](FeatureName name, const Vec2& uv, double conf) {
    Feature& ft = out.features[out.feature_count++];
    ft.name = name, ft.uv = uv, ft.confidence = std::clamp(conf, 0.0, 1.0);
  };
  auto desired_dist = [&](const Vec2& uv) {
    return fc.desired_uv ? (uv - Vec2((*fc.desired_uv)[0], (*fc.desired_uv)[1])).norm() : 0.0;
  };
  Line2 lines[5];
  Corner corners[4];
  out.feature_count = 0;
  const JointType joint = cfg_.joint;

  // Two separate pieces, points [.., le] and [rs, ..]: fit each near the split (a piece
  // may bend further away). Across a break, the ends are where each piece's brightness
  // ends; across a step without one (step_only), the pieces' last points.
  auto pieces = [&](int le, int rs, bool step_only) {
      const double reach = kCornerWindowArms * fc.d2_step_px;
      for (int s = 0; s < 2; ++s) {
        std::size_t from = s == 0 ? 0 : uz(rs), to = s == 0 ? uz(le) + 1 : n_points_;
        if (s == 0)
          while (from < to && px_[from] < px_[uz(le)] - reach) ++from;
        else
          while (to > from && px_[to - 1] > px_[uz(rs)] + reach) --to;
        const std::size_t m = to - from;
        auto l = ransac_line({px_.data() + from, m}, {py_.data() + from, m}, fc.ransac_inlier_px,
                             fc.ransac_iterations, {mask_.data(), m});
        if (!l) return fail("a stripe piece beside the break cannot be fitted");
        lines[s] = *l;
      }
      const double ul = step_only ? px_[uz(le)] : segment_end(f, lines[0], static_cast<int>(px_[uz(le)]), +1, background_);
      const double ur = step_only ? px_[uz(rs)] : segment_end(f, lines[1], static_cast<int>(px_[uz(rs)]), -1, background_);
      const Vec2 a = on_line(lines[0], ul), b = on_line(lines[1], ur);
      const double conf = 1.0 / (1.0 + (lines[0].rms + lines[1].rms) / fc.ransac_inlier_px);
      main_ = lines[0].inliers >= lines[1].inliers ? lines[0] : lines[1];
      out.main_line = main_, out.has_main_line = true;
      const auto ha = sensor_.pixel_to_camera(a), hb = sensor_.pixel_to_camera(b);
      if (!ha || !hb) return fail("the stripe ends do not triangulate");
      if (joint == JointType::butt) {
        if (b.x() <= a.x()) return fail("butt: the stripe pieces overlap, no gap");
        // A stripe that fades over a dark, low-reflectance band leaves a long hole
        // with nothing of a joint in it: missing stripe, not a gap.
        if (fc.max_gap_px > 0 && b.x() - a.x() > fc.max_gap_px)
          return fail("butt: the stripe is missing over more than max_gap_px (a dim surface, not a gap)");
        add(FeatureName::left_edge, a, conf);
        add(FeatureName::right_edge, b, conf);
        // The middle of the gap in 3-D (the image midpoint is off by perspective).
        const auto mid = sensor_.camera_to_pixel(0.5 * (ha.point + hb.point));
        out.seam.uv = mid ? *mid : 0.5 * (a + b);
      } else {
        // Lap with the step face unseen: the nearer piece is the upper plate; the
        // inner corner lies under its edge, square to the lower plate.
        const bool a_upper = ha.point.norm() < hb.point.norm();
        const Vec3 e = a_upper ? ha.point : hb.point;
        const Line2& lower = lines[a_upper ? 1 : 0];
        const auto l0 = sensor_.pixel_to_camera(lower.at(-50)), l1 = sensor_.pixel_to_camera(lower.at(50));
        if (!l0 || !l1) return fail("lap: the lower plate does not triangulate");
        const Vec3 d = (l1.point - l0.point).normalized();
        const auto root = sensor_.camera_to_pixel(l0.point + d * d.dot(e - l0.point));
        if (!root) return fail("lap: the inner corner does not project");
        add(FeatureName::edge, a_upper ? a : b, conf);
        add(FeatureName::root, *root, 0.8 * conf);  // hidden under the edge: inferred
        out.seam.uv = *root;
      }
      measure(lines, out);
      return true;
  };
  if (joint == JointType::butt || joint == JointType::lap) {
    int le = -1, rs = -1;
    if (find_break(joint == JointType::butt, le, rs)) return pieces(le, rs, false);
    if (joint == JointType::butt) return fail("butt: no gap in the stripe");
  }

  if (method == VisionMethod::geometric_centre) {
    // Candidates: b1, bottom, b2, gravity-centre foot.
    if (joint == JointType::multi_pass) {
      const double depth = std::abs(main_.distance(candidates_[1].uv));
      const double conf = std::min(1.0, depth / (4 * fc.border_px)) / (1.0 + main_.rms);
      add(FeatureName::left_edge, candidates_[0].uv, conf);
      add(FeatureName::right_edge, candidates_[2].uv, conf);
      add(FeatureName::centre, candidates_[3].uv, conf);
      out.seam.uv = candidates_[3].uv;
      lines[0] = lines[1] = main_;
      measure(lines, out);
      return true;
    }
    for (int j = 0; j < 3; ++j) corners[j].u = candidates_[j].uv.x(), corners[j].uv = candidates_[j].uv;
    if (!refine_corners(corners, 3, lines)) return fail("v-groove: a groove side is too short to fit");
    add(FeatureName::left_edge, corners[0].uv, corners[0].confidence);
    add(FeatureName::right_edge, corners[2].uv, corners[2].confidence);
    add(FeatureName::root, corners[1].uv, corners[1].confidence);
    out.seam.uv = corners[1].uv;
    Line2 plates[2] = {lines[0], lines[3]};
    measure(plates, out);
    return true;
  }

  // A V-groove whose turning points give no root and edge pair (a rounded bottom, an
  // edge outside the frame): the root alone, where two straight sides meet in a valley,
  // at their lines' intersection. Unsure without its edges: confidence halved.
  auto scanned_root = [&](const char* why) {
    const int i = scan_groove_root();
    if (i < 0) return fail(why);
    // A rounded bottom pulls the best split to one side of it: move the split to the
    // sides' intersection until it settles.
    // One that never settles has no crisp corner (a flat-bottomed valley): refused.
    Vec2 at(px_[uz(i)], py_[uz(i)]);
    bool settled = false;
    for (int it = 0; it < 16 && !settled; ++it) {
      Line2 side[2];
      if (two_line_score(at.x(), side) < kMinTwoLineScore) break;
      const auto x = intersect(side[0], side[1], std::sin(0.03));
      if (!x) break;
      settled = std::abs(x->x() - at.x()) < 1.0;
      at = *x;
    }
    if (!settled) return fail(why);
    corners[0].u = at.x(), corners[0].uv = at;
    if (!refine_corners(corners, 1, lines) || !corners[0].refined || corners[0].confidence < kMinScannedRootConfidence)
      return fail(why);
    add(FeatureName::root, corners[0].uv, 0.5 * corners[0].confidence);
    out.seam.uv = corners[0].uv;
    return true;
  };

  // Second difference: pick corners among the turning points.
  const std::size_t nc = n_candidates_;
  int step_le = -1, step_rs = -1;  // lap: a small step the corners do not resolve
  if (nc == 0) {
    if (joint == JointType::v_groove) return scanned_root("no turning point in the stripe");
    return joint == JointType::lap && find_step(step_le, step_rs) ? pieces(step_le, step_rs, true)
                                                                  : fail("no turning point in the stripe");
  }
  if (joint == JointType::v_groove || joint == JointType::fillet) {
    // The root: a deep candidate on the groove side (nearest the desired point, §6.3).
    double deepest = 0;
    for (std::size_t i = 0; i < nc; ++i)
      if (candidates_[i].dev * groove_sign_ > deepest) deepest = candidates_[i].dev * groove_sign_;
    int root = -1;
    double best = 1e300;
    for (std::size_t i = 0; i < nc; ++i) {
      const Candidate& cd = candidates_[i];
      const double depth = cd.dev * groove_sign_;
      if (joint == JointType::v_groove && depth < 0.5 * deepest) continue;
      // A fillet's root: the turning point best explained by two straight plates,
      // not the strongest second difference (a step to another surface, a glint).
      const double fit = joint == JointType::fillet ? two_line_score(cd.uv.x()) : 0.0;
      if (joint == JointType::fillet && fit < kMinTwoLineScore) continue;
      const double key = fc.desired_uv ? desired_dist(cd.uv) : -(joint == JointType::v_groove ? depth : fit);
      if (key < best) best = key, root = static_cast<int>(i);
    }
    if (root < 0 && joint == JointType::v_groove) return scanned_root("no turning point on the groove side");
    if (root < 0) return fail("fillet: no corner that two straight plates explain");
    const Candidate& rc = candidates_[uz(root)];
    if (joint == JointType::fillet) {
      corners[0].u = rc.uv.x(), corners[0].uv = rc.uv;
      if (!refine_corners(corners, 1, lines)) return fail("fillet: a plate is too short to fit");
      add(FeatureName::root, corners[0].uv, corners[0].confidence);
      out.seam.uv = corners[0].uv;
      return true;
    }
    // Edges: the strongest opposite-curvature turning point on each side of the root.
    int left = -1, right = -1;
    // A groove side must leave enough points to fit between its corners.
    const double min_sep = fc.min_segment_points + 2.0 * fc.corner_exclusion_px;
    for (std::size_t i = 0; i < nc; ++i) {
      const Candidate& cd = candidates_[i];
      if (cd.d2 * rc.d2 >= 0 || std::abs(cd.uv.x() - rc.uv.x()) < min_sep) continue;
      int& side = cd.uv.x() < rc.uv.x() ? left : right;
      if (side < 0 || std::abs(cd.d2) > std::abs(candidates_[uz(side)].d2)) side = static_cast<int>(i);
    }
    if ((left < 0 || right < 0) && single_bevel(rc, out)) return true;
    if (left < 0 || right < 0)
      return scanned_root(left < 0 ? "v-groove: no edge left of the root" : "v-groove: no edge right of the root");
    const Candidate* pick[3] = {&candidates_[uz(left)], &rc, &candidates_[uz(right)]};
    for (int j = 0; j < 3; ++j) corners[j].u = pick[j]->uv.x(), corners[j].uv = pick[j]->uv;
    if (!refine_corners(corners, 3, lines)) return fail("v-groove: a groove side is too short to fit");
    add(FeatureName::left_edge, corners[0].uv, corners[0].confidence);
    add(FeatureName::right_edge, corners[2].uv, corners[2].confidence);
    add(FeatureName::root, corners[1].uv, corners[1].confidence);
    out.seam.uv = corners[1].uv;
    Line2 plates[2] = {lines[0], lines[3]};
    measure(plates, out);
    return true;
  }
  if (joint == JointType::lap) {
    // The step: the adjacent pair of opposite-curvature turning points with the
    // largest combined second difference.
    int a = -1;
    double best = 0;
    for (std::size_t i = 0; i + 1 < nc; ++i) {
      const Candidate &p = candidates_[i], &q = candidates_[i + 1];
      if (p.d2 * q.d2 >= 0) continue;
      const double s = std::abs(p.d2) + std::abs(q.d2);
      if (s > best) best = s, a = static_cast<int>(i);
    }
    if (a < 0) return find_step(step_le, step_rs) ? pieces(step_le, step_rs, true) : fail("lap: no step in the stripe");
    for (int j = 0; j < 2; ++j) corners[j].u = candidates_[uz(a + j)].uv.x(), corners[j].uv = candidates_[uz(a + j)].uv;
    if (!refine_corners(corners, 2, lines)) return fail("lap: a plate or the step face is too short to fit");
    const auto h0 = sensor_.pixel_to_camera(corners[0].uv), h1 = sensor_.pixel_to_camera(corners[1].uv);
    if (!h0 || !h1) return fail("lap: the corners do not triangulate");
    const int e = h0.point.norm() < h1.point.norm() ? 0 : 1;
    add(FeatureName::edge, corners[e].uv, corners[e].confidence);
    add(FeatureName::root, corners[1 - e].uv, corners[1 - e].confidence);
    out.seam.uv = corners[1 - e].uv;
    Line2 plates[2] = {lines[0], lines[2]};
    measure(plates, out);
    return true;
  }
  return fail("joint type not handled by the second-difference method");
}

// A single-bevel groove: one side bevelled, the other square, i.e. a (nearly) vertical
// wall that shows as a jump in the stripe right beside the root, out of the groove by
// at least half the root's depth. Edges: where the bevel leaves the plate on its side
// (the two lines' intersection), and the wall's top; the root is the bevel line at the
// wall. False (nothing added) when no such wall and bevel are there.
bool Pipeline::single_bevel(const Candidate& rc, FrameResult& out) noexcept {
  const auto& fc = cfg_.features;
  const double excl = fc.corner_exclusion_px, reach = kCornerWindowArms * fc.d2_step_px;
  const double ru = rc.uv.x(), root_depth = rc.dev * groove_sign_;
  auto depth = [&](std::size_t i) { return groove_sign_ * main_.distance(Vec2(px_[i], py_[i])); };
  if (root_depth <= 0 || n_points_ < 2) return false;
  // The wall: the consecutive pair within an arm of the root with the steepest rise.
  std::size_t wall = 0;  // index of the pair's second point
  double best = 0.5 * root_depth;
  for (std::size_t i = 1; i < n_points_; ++i) {
    const double du = px_[i] - px_[i - 1], rise = std::abs(depth(i) - depth(i - 1));
    const double near_u = std::min(std::abs(px_[i - 1] - ru), std::abs(px_[i] - ru));
    if (near_u > fc.d2_step_px || rise < 2 * du) continue;
    const bool right_wall = px_[i - 1] >= ru - excl;  // bottom at i-1, top at i
    const double d_bottom = depth(right_wall ? i - 1 : i), d_top = depth(right_wall ? i : i - 1);
    if (d_bottom - d_top >= best) best = d_bottom - d_top, wall = i;
  }
  if (wall == 0) return false;
  const bool right_wall = px_[wall - 1] >= ru - excl;
  const double wu = 0.5 * (px_[wall - 1] + px_[wall]);
  const double dir = right_wall ? -1.0 : 1.0;  // from the wall towards the bevel
  // Points with dir * (u - from) in (lo, hi], as an index range (px_ is sorted).
  auto range = [&](double from, double lo, double hi, std::size_t& i0, std::size_t& i1) {
    const double a = dir > 0 ? from + lo : from - hi, b = dir > 0 ? from + hi : from - lo;
    i0 = static_cast<std::size_t>(std::upper_bound(px_.data(), px_.data() + n_points_, a) - px_.data());
    i1 = static_cast<std::size_t>(std::upper_bound(px_.data(), px_.data() + n_points_, b) - px_.data());
    return i1 > i0 && static_cast<int>(i1 - i0) >= fc.min_segment_points;
  };
  auto fit = [&](std::size_t i0, std::size_t i1) {
    return ransac_line({px_.data() + i0, i1 - i0}, {py_.data() + i0, i1 - i0}, fc.ransac_inlier_px,
                       fc.ransac_iterations, {mask_.data(), i1 - i0});
  };
  std::size_t i0 = 0, i1 = 0;
  // The plate beyond the wall, and the plate on the bevel's side (RANSAC: mostly plate).
  if (!range(wu, -reach, 0.0, i0, i1)) return false;
  const auto top_plate = fit(i0, i1);
  if (!range(wu, excl, reach, i0, i1)) return false;
  const auto bevel_plate = fit(i0, i1);
  if (!top_plate || !bevel_plate) return false;
  // Walking from the root up the bevel: its first point back on the plate.
  const double on_plate = kMinStepInliers * fc.ransac_inlier_px;
  double eu = -1;
  for (std::size_t k = i0; k < i1; ++k) {
    const std::size_t i = dir > 0 ? k : i1 - 1 - (k - i0);
    if (dir * (px_[i] - ru) < excl) continue;
    if (std::abs(bevel_plate->distance(Vec2(px_[i], py_[i]))) <= on_plate) {
      eu = px_[i];
      break;
    }
  }
  if (eu < 0 || !range(ru, excl, dir * (eu - ru) - excl, i0, i1)) return false;
  const auto bevel = fit(i0, i1);
  if (!bevel) return false;
  const auto edge = intersect(*bevel_plate, *bevel, std::sin(0.03));
  // The edge lies between the bevel's first plate point (within an arm) and the root.
  if (!edge || dir * (edge->x() - ru) <= excl || dir * (edge->x() - eu) > fc.d2_step_px) return false;
  const Vec2 root = on_line(*bevel, wu), top = on_line(*top_plate, wu);
  if (groove_sign_ * (main_.distance(root) - main_.distance(top)) < 0.5 * root_depth) return false;
  const double q_fit = 1.0 / (1.0 + (bevel_plate->rms + bevel->rms + top_plate->rms) / fc.ransac_inlier_px);
  const double q_angle = std::min(1.0, angle_between(*bevel_plate, *bevel) / 0.15);
  const double inl = std::min({static_cast<double>(bevel->inliers) / static_cast<double>(i1 - i0), 1.0});
  const double conf = q_fit * q_angle * inl;
  auto add = [&](FeatureName name, const Vec2& uv, double c) {
    Feature& ft = out.features[out.feature_count++];
    ft.name = name, ft.uv = uv, ft.confidence = std::clamp(c, 0.0, 1.0);
  };
  add(FeatureName::left_edge, right_wall ? *edge : top, right_wall ? conf : 0.8 * conf);
  add(FeatureName::right_edge, right_wall ? top : *edge, right_wall ? 0.8 * conf : conf);
  add(FeatureName::root, root, 0.8 * conf);  // on the bevel line at the wall: inferred
  out.seam.uv = root;
  Line2 plates[2] = {right_wall ? *bevel_plate : *top_plate, right_wall ? *top_plate : *bevel_plate};
  measure(plates, out);
  return true;
}

bool Pipeline::triangulate(FrameResult& out) noexcept {
  for (std::size_t i = 0; i < out.feature_count; ++i) {
    const auto hit = sensor_.pixel_to_camera(out.features[i].uv);
    if (!hit) {
      out.status = Status::triangulation_failed, out.reason = "a feature's ray misses the laser plane";
      return false;
    }
    out.features[i].xyz = hit.point;
  }
  const auto hit = sensor_.pixel_to_camera(out.seam.uv);
  if (!hit) {
    out.status = Status::triangulation_failed, out.reason = "the seam point's ray misses the laser plane";
    return false;
  }
  out.seam.xyz = hit.point;
  double conf = 1;
  for (std::size_t i = 0; i < out.feature_count; ++i) conf = std::min(conf, out.features[i].confidence);
  out.seam.confidence = conf;
  out.seam.name = out.feature_count ? out.features[out.feature_count - 1].name : FeatureName::root;
  out.status = Status::ok;
  return true;
}

// gap, mismatch and area in the laser plane, mm. plates[0] / plates[1] are the
// surface lines left and right of the joint (image).
void Pipeline::measure(const Line2* plates, FrameResult& out) noexcept {
  out.gap_mm = out.mismatch_mm = out.area_mm2 = kNaN;
  const Feature* l = nullptr;
  const Feature* r = nullptr;
  for (std::size_t i = 0; i < out.feature_count; ++i) {
    const FeatureName n = out.features[i].name;
    if (n == FeatureName::left_edge || n == FeatureName::edge) l = &out.features[i];
    if (n == FeatureName::right_edge || (n == FeatureName::root && out.joint == JointType::lap)) r = &out.features[i];
  }
  if (!l || !r) return;
  const auto a = sensor_.pixel_to_camera(l->uv), b = sensor_.pixel_to_camera(r->uv);
  if (!a || !b) return;
  if (out.joint != JointType::lap) out.gap_mm = (b.point - a.point).norm();
  // Mismatch: distance of the right point from the left plate's surface line (3-D).
  const Line2& lp = plates[0];
  const auto p0 = sensor_.pixel_to_camera(lp.at(-50)), p1 = sensor_.pixel_to_camera(lp.at(50));
  if (p0 && p1) {
    const Vec3 d = (p1.point - p0.point).normalized();
    const Vec3 w = b.point - p0.point;
    out.mismatch_mm = (w - d * d.dot(w)).norm();
  }
  if (out.joint == JointType::lap) return;
  // Area between the profile and the straight line joining the edges (shoelace in 3-D).
  Vec3 acc = Vec3::Zero();
  Vec3 prev = a.point;
  for (std::size_t i = 0; i < n_points_; ++i) {
    if (px_[i] <= l->uv.x() || px_[i] >= r->uv.x()) continue;
    const auto h = sensor_.pixel_to_camera({px_[i], py_[i]});
    if (!h) continue;
    acc += prev.cross(h.point);
    prev = h.point;
  }
  acc += prev.cross(b.point) + b.point.cross(a.point);
  out.area_mm2 = 0.5 * acc.norm();
}

// Gross-error gate on the seam point's track. A track is trusted once
// kConfirmFrames consecutive frames agree; until then a disagreeing frame restarts
// it (so one bad first frame cannot lock the gate onto itself).
void Pipeline::gate(FrameResult& out) noexcept {
  constexpr int kConfirmFrames = 3;
  if (!cfg_.gating.enabled) return;
  const double jump = track_count_ > 0 ? (out.seam.uv - track_uv_).norm() : 0.0;
  const bool agrees = track_count_ > 0 && jump <= cfg_.gating.max_jump_px;
  if (track_count_ >= kConfirmFrames && !agrees && rejections_ + 1 < cfg_.gating.reacquire_frames) {
    ++rejections_;
    out.status = Status::gated;
    out.reason = "gross error: the seam point jumped away from its track";
    out.gate_jump_px = jump;
    out.feature_count = 0;
    return;
  }
  track_count_ = agrees ? track_count_ + 1 : 1;
  track_uv_ = out.seam.uv;
  rejections_ = 0;
}

void Pipeline::update_roi(const FrameResult& out) noexcept {
  const auto& cl = out.centre;
  if (!cfg_.roi.enabled || !(out.status == Status::ok || out.status == Status::gated)) {
    roi_valid_ = false;
    return;
  }
  const int m = cfg_.roi.margin_rows;
  int x0 = -1, x1 = -1;
  for (int c = cl.first; c <= cl.last; ++c) {
    const auto s = cl.state[uz(c)];
    if (s == CentreState::measured || s == CentreState::interpolated) x1 = c, x0 = x0 < 0 ? c : x0;
  }
  if (x0 < 0) {
    roi_valid_ = false;
    return;
  }
  roi_x0_ = std::max(0, x0 - cfg_.roi.margin_cols), roi_x1_ = std::min(width_ - 1, x1 + cfg_.roi.margin_cols);
  roi_y0_ = height_, roi_y1_ = -1;
  // Per column: the last centre +- margin; across holes, the span of both sides.
  float last_v = cl.v[uz(x0)];
  for (int c = roi_x0_; c <= roi_x1_; ++c) {
    const auto ci = uz(c);
    const bool have = c >= cl.first && c <= cl.last &&
                      (cl.state[ci] == CentreState::measured || cl.state[ci] == CentreState::interpolated);
    float lo = last_v, hi = last_v;
    if (have) {
      lo = hi = cl.v[ci], last_v = cl.v[ci];
    } else {
      int k = c + 1;
      while (k <= x1 && !(cl.state[uz(k)] == CentreState::measured || cl.state[uz(k)] == CentreState::interpolated)) ++k;
      if (k <= x1) lo = std::min(lo, cl.v[uz(k)]), hi = std::max(hi, cl.v[uz(k)]);
    }
    roi_lo_[ci] = std::max(0, static_cast<int>(lo) - m);
    roi_hi_[ci] = std::min(height_ - 1, static_cast<int>(hi) + 1 + m);
    roi_y0_ = std::min(roi_y0_, roi_lo_[ci]), roi_y1_ = std::max(roi_y1_, roi_hi_[ci]);
  }
  roi_valid_ = true;
}

void Pipeline::remember_frame(const ImageView& f) noexcept {
  if (!use_min_) return;
  // Only the rows the next frame will search: the ROI band, or everything.
  const int y0 = roi_valid_ ? roi_y0_ : 0, y1 = roi_valid_ ? roi_y1_ : height_ - 1;
  for (int r = y0; r <= y1; ++r)
    std::memcpy(prev_.data() + uz(r) * uz(width_), f.data + uz(r) * f.stride, uz(width_));
  prev_y0_ = y0, prev_y1_ = y1;
}

}  // namespace seamtrack::vision
