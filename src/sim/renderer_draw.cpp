// The renderer's drawing primitives: blurred stripe profiles, spots and runs
// accumulated into the float canvas before compose() quantises it.
#include <algorithm>
#include <cmath>

#include "seamtrack/sim/random.hpp"
#include "seamtrack/sim/renderer.hpp"

namespace seamtrack::sim {

using geometry::Vec2;

void Renderer::draw_column_gauss(int u, double v, double sn, double sf, double peak, bool far_down) noexcept {
  if (u < 0 || u >= w_ || peak <= 0) return;
  const double s_up = far_down ? sn : sf, s_down = far_down ? sf : sn;
  const int vc = int(std::floor(v));
  // Walk out from the centre both ways; exp(-d^2/2s^2) by recurrence (two multiplies a pixel).
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? s_up : s_down, step = side == 0 ? -1.0 : 1.0;
    int y = side == 0 ? vc : vc + 1;
    const double d0 = y - v;
    const int n = int(std::ceil(3.5 * s)) + 1;
    double g = peak * std::exp(-0.5 * d0 * d0 / (s * s));
    double r = std::exp(-(2 * d0 * step + 1) / (2 * s * s));  // g(d0 + step) / g(d0)
    const double q = std::exp(-1 / (s * s));
    for (int k = 0; k < n; ++k, y += int(step), g *= r, r *= q) {
      if (y < 0 || y >= h_) break;
      const std::size_t idx = std::size_t(y) * std::size_t(w_) + std::size_t(u);
      light_[idx] = std::max(light_[idx], float(g) * speckle_at(idx));
    }
  }
}

void Renderer::draw_row_gauss(int v, double u, double sn, double sf, double peak, bool far_right) noexcept {
  if (v < 0 || v >= h_ || peak <= 0) return;
  const double s_left = far_right ? sn : sf, s_right = far_right ? sf : sn;
  const int u0 = std::max(0, int(std::floor(u - 3.5 * s_left))),
            u1 = std::min(w_ - 1, int(std::ceil(u + 3.5 * s_right)));
  for (int x = u0; x <= u1; ++x) {
    const double d = x - u, s = d < 0 ? s_left : s_right;
    const std::size_t idx = std::size_t(v) * std::size_t(w_) + std::size_t(x);
    light_[idx] = std::max(light_[idx], float(peak * std::exp(-0.5 * d * d / (s * s))) * speckle_at(idx));
  }
}

// A steep piece of stripe (du/dv = its inverse slope in the image) has its far side where
// far_dir_ points across it, as the column case's far_is_down_: the row's +u side is far
// when far_dir_ lies on the same side of the stripe's image line as +u.
bool Renderer::far_is_right(double du_dv) const noexcept { return far_dir_.x() - du_dv * far_dir_.y() > 0; }

void Renderer::draw_disc(const Vec2& c, double sigma, double peak) noexcept {
  if (!(c.x() > -50 && c.x() < w_ + 50 && c.y() > -50 && c.y() < h_ + 50)) return;  // also keeps the int casts defined
  const int u0 = std::max(0, int(std::floor(c.x() - 3 * sigma))),
            u1 = std::min(w_ - 1, int(std::ceil(c.x() + 3 * sigma)));
  const int v0 = std::max(0, int(std::floor(c.y() - 3 * sigma))),
            v1 = std::min(h_ - 1, int(std::ceil(c.y() + 3 * sigma)));
  if (u1 < u0 || v1 < v0 || u1 - u0 >= 64) return;
  // Separable: exp(-(x^2 + y^2) / 2s^2) = exp(-x^2 / 2s^2) exp(-y^2 / 2s^2).
  float gx[64];
  for (int x = u0; x <= u1; ++x)
    gx[x - u0] = float(peak * std::exp(-0.5 * (x - c.x()) * (x - c.x()) / (sigma * sigma)));
  for (int y = v0; y <= v1; ++y) {
    const float gy = float(std::exp(-0.5 * (y - c.y()) * (y - c.y()) / (sigma * sigma)));
    float* row = light_.data() + std::size_t(y) * std::size_t(w_);
    for (int x = u0; x <= u1; ++x) row[x] = std::max(row[x], gx[x - u0] * gy);
  }
}

namespace {
// Standard normal CDF: the fraction of a blurred half-line's light at distance z sigma inside its end.
double phi(double z) noexcept { return 0.5 * std::erfc(-z * M_SQRT1_2); }
}  // namespace

// A stripe run ends where its surface ends (a plate edge, an unseen face) or turns
// onto a much dimmer face (a butt joint's gap wall, lit at grazing incidence): the
// lens blurs that end like any edge, so along the stripe the brightness goes from
// the run's own to level[e] times it (0 at a true end) through Phi of the distance,
// half-way exactly at the end point, inside and beyond it. level[e] = 1: no fade.
void Renderer::draw_run(std::span<const Sample> run, float scale, float dv, const double level[2]) noexcept {
  const double skew = scene_.optics.skew;
  const Vec2 off(0, dv);
  if (run.size() == 1 || (run.front().pixel - run.back().pixel).squaredNorm() < 1e-6) {
    draw_disc(run.front().pixel + off, run.front().sigma, run.front().intensity * scale);
    return;
  }
  // Ends and their outward directions (the first/last sample apart from the end).
  const Vec2 p0 = run.front().pixel + off, p1 = run.back().pixel + off;
  std::size_t k0 = 1, k1 = run.size() - 2;
  while (k0 + 1 < run.size() && (run[k0].pixel + off - p0).squaredNorm() < 1e-6) ++k0;
  while (k1 > 0 && (run[k1].pixel + off - p1).squaredNorm() < 1e-6) --k1;
  const Vec2 t0 = (p0 - run[k0].pixel - off).normalized(), t1 = (p1 - run[k1].pixel - off).normalized();
  const double s0 = run.front().sigma, s1 = run.back().sigma;
  auto end_factor = [&](const Vec2& x) {
    const double d0 = (p0 - x).dot(t0), d1 = (p1 - x).dot(t1);  // inside distances, px
    const double f0 = level[0] < 1 && d0 < 4 * s0 ? level[0] + (1 - level[0]) * phi(d0 / s0) : 1.0;
    const double f1 = level[1] < 1 && d1 < 4 * s1 ? level[1] + (1 - level[1]) * phi(d1 / s1) : 1.0;
    return f0 * f1;
  };
  for (std::size_t i = 0; i + 1 < run.size(); ++i) {
    const Sample &a = run[i], &b = run[i + 1];
    const Vec2 pa = a.pixel + off, pb = b.pixel + off;
    const double du = pb.x() - pa.x(), dvv = pb.y() - pa.y();
    if (std::abs(du) >= std::abs(dvv)) {
      if (du == 0) continue;
      const double stretch = std::sqrt(1 + (dvv / du) * (dvv / du));
      const int u0 = int(std::floor(std::min(pa.x(), pb.x()))) + 1, u1 = int(std::floor(std::max(pa.x(), pb.x())));
      for (int u = std::max(u0, 0); u <= std::min(u1, w_ - 1); ++u) {
        const double t = (u - pa.x()) / du;
        const double sg = (a.sigma + t * (b.sigma - a.sigma)) * stretch;
        const Vec2 x(u, pa.y() + t * dvv);
        draw_column_gauss(u, x.y(), sg, sg * skew,
                          (a.intensity + t * (b.intensity - a.intensity)) * scale * end_factor(x), far_is_down_);
      }
    } else {
      const double stretch = std::sqrt(1 + (du / dvv) * (du / dvv));
      const bool far_right = far_is_right(du / dvv);
      const int v0 = int(std::floor(std::min(pa.y(), pb.y()))) + 1, v1 = int(std::floor(std::max(pa.y(), pb.y())));
      for (int v = std::max(v0, 0); v <= std::min(v1, h_ - 1); ++v) {
        const double t = (v - pa.y()) / dvv;
        const Vec2 x(pa.x() + t * du, v);
        const double sg = (a.sigma + t * (b.sigma - a.sigma)) * stretch;
        draw_row_gauss(v, x.x(), sg, sg * skew, (a.intensity + t * (b.intensity - a.intensity)) * scale * end_factor(x),
                       far_right);
      }
    }
  }
  // Beyond each end: the blurred tail, continuing the end's direction for 4 sigma.
  for (int e = 0; e < 2; ++e) {
    if (level[e] >= 1) continue;
    const Vec2 p = e == 0 ? p0 : p1, t = e == 0 ? t0 : t1;
    const double sg = e == 0 ? s0 : s1;
    const double peak = (e == 0 ? run.front().intensity : run.back().intensity) * scale;
    auto tail = [&](double d) { return peak * (level[e] + (1 - level[e]) * phi(-d / sg)); };
    if (std::abs(t.x()) >= std::abs(t.y())) {
      const int step = t.x() > 0 ? 1 : -1;
      for (int u = step > 0 ? int(std::floor(p.x())) + 1 : int(std::ceil(p.x())) - 1;; u += step) {
        const double d = (u - p.x()) / t.x();
        if (d > 4 * sg || u < -1 || u > w_) break;
        draw_column_gauss(u, p.y() + d * t.y(), sg / std::abs(t.x()), sg * skew / std::abs(t.x()), tail(d),
                          far_is_down_);
      }
    } else {
      const int step = t.y() > 0 ? 1 : -1;
      for (int v = step > 0 ? int(std::floor(p.y())) + 1 : int(std::ceil(p.y())) - 1;; v += step) {
        const double d = (v - p.y()) / t.y();
        if (d > 4 * sg || v < -1 || v > h_) break;
        draw_row_gauss(v, p.x() + d * t.x(), sg / std::abs(t.y()), sg * skew / std::abs(t.y()), tail(d),
                       far_is_right(t.x() / t.y()));
      }
    }
  }
}

// Dims the stripe drawn so far (direct, ghost, reflections: not the arc, not spatter) over
// a few column stretches, with 4 px ramps at their ends; the truth follows.
void Renderer::draw_dropouts(std::uint64_t seed, GroundTruth& gt) noexcept {
  const auto& d = scene_.disturbances.dropout;
  if (!d.enabled) return;
  constexpr double kRamp = 4;
  SplitMix rng(seed ^ 0x64726f70ull);
  const std::size_t w = std::size_t(w_);
  for (int i = 0; i < std::min(d.count, kMaxDropouts); ++i) {
    const double len = d.length_px * (0.5 + rng.uniform());
    const double u0 = rng.uniform() * w_ - len / 2, u1 = u0 + len;
    gt.dropouts[gt.n_dropouts++] = {float(u0), float(u1)};
    const int a = std::max(0, int(std::ceil(u0))), b = std::min(w_ - 1, int(std::floor(u1)));
    for (int u = a; u <= b; ++u) {
      const double inside = std::min(u - u0, u1 - u);
      const float f = float(d.residual + (1 - d.residual) * (1 - std::clamp(inside / kRamp, 0.0, 1.0)));
      gt.centre_intensity[std::size_t(u)] *= f;
      for (std::size_t v = 0; v < std::size_t(h_); ++v) light_[v * w + std::size_t(u)] *= f;
    }
  }
  // A feature in a stretch dimmed below half is not seen.
  if (d.residual >= 0.5) return;
  auto dimmed = [&](double u) {
    for (std::size_t k = 0; k < gt.n_dropouts; ++k)
      if (u > gt.dropouts[k][0] + kRamp / 2 && u < gt.dropouts[k][1] - kRamp / 2) return true;
    return false;
  };
  for (auto& fp : gt.features)
    if (fp.on_stripe && dimmed(fp.pixel.x())) fp.on_stripe = false;
  gt.seam_point.on_stripe = gt.features[std::size_t(gt.seam_feature)].on_stripe;
  for (std::size_t i = 0; i < profile_.n_defining; ++i)
    if (dimmed(defining_px_[i].x())) gt.joint_visible = false;
}

}  // namespace seamtrack::sim
