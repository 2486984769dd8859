// The renderer's exact ground truth beyond the centre line: feature points, the
// multi-pass geometric centre (32) and the measurement truth in the laser plane.
#include <algorithm>
#include <cmath>

#include "seamtrack/sim/renderer.hpp"

namespace seamtrack::sim {

using geometry::Vec2;
using geometry::Vec3;

FeaturePoint Renderer::point_truth(const Profile& p, const Vec2& q) const noexcept {
  FeaturePoint fp;
  fp.defined = true;
  Hit hit{};
  if (!locate(q.x(), q.y(), seam_s_, hit)) return fp;
  fp.world = hit.world;
  fp.camera = c_T_w_ * hit.world;
  fp.end_effector = sensor_.e_T_c() * fp.camera;
  if (auto px = sensor_.camera().project(fp.camera)) fp.pixel = *px;
  fp.in_image = fp.pixel.x() >= -0.5 && fp.pixel.x() <= w_ - 0.5 && fp.pixel.y() >= -0.5 && fp.pixel.y() <= h_ - 0.5;
  // On the stripe if it lies on a surface segment that is lit and seen (a corner
  // lies on two: one of them may face away).
  for (std::size_t i = 0; i < p.size && fp.in_image && !fp.on_stripe; ++i) {
    const auto& s = p.segments[i];
    const Vec2 e = s.b - s.a;
    const double t = std::clamp((q - s.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    if ((s.a + t * e - q).norm() < 1e-6)
      fp.on_stripe = sees(p, hit, q.x(), q.y(), i, true) && sees(p, hit, q.x(), q.y(), i, false);
  }
  return fp;
}

void Renderer::fill_feature(const Profile& p, Feature f, FeaturePoint& fp) const noexcept {
  fp = FeaturePoint{};
  const std::size_t k = std::size_t(f);
  if (!p.has_feature[k] || f == Feature::centre || f == Feature::centre_foot) return;
  fp = point_truth(p, p.feature[k]);
}

void Renderer::joint_visibility(GroundTruth& gt) noexcept {
  gt.joint_visible = profile_.n_defining > 0;
  for (std::size_t i = 0; i < profile_.n_defining; ++i) {
    const FeaturePoint fp = point_truth(profile_, profile_.defining[i]);
    defining_px_[i] = fp.pixel;
    gt.joint_visible = gt.joint_visible && fp.on_stripe;
  }
}

void Renderer::geometric_centre(GroundTruth& gt) const noexcept {
  auto& le = gt.features[std::size_t(Feature::left_edge)];
  auto& re = gt.features[std::size_t(Feature::right_edge)];
  if (!profile_.has_feature[std::size_t(Feature::centre)] || !le.defined || !re.defined) return;
  auto& c = gt.features[std::size_t(Feature::centre)];
  auto& foot = gt.features[std::size_t(Feature::centre_foot)];
  c.defined = foot.defined = true;
  // (32) on the clean profile, between the edges, against the main vector through them.
  const Vec2 a = le.pixel, b = re.pixel;
  if (b.x() == a.x()) return;
  const double slope = (b.y() - a.y()) / (b.x() - a.x());
  double area = 0, mu = 0, mv = 0;
  const int u0 = std::max(0, int(std::ceil(std::min(a.x(), b.x())))),
            u1 = std::min(w_ - 1, int(std::floor(std::max(a.x(), b.x()))));
  for (int u = u0; u <= u1; ++u) {
    const double yp = clean_v_[std::size_t(u)];
    if (std::isnan(yp)) continue;
    const double yv = a.y() + slope * (u - a.x());
    area += yp - yv;
    mu += u * (yp - yv);
    mv += 0.5 * (yp * yp - yv * yv);
  }
  if (area == 0) return;
  c.pixel = {mu / area, mv / area};
  const Vec2 d = (b - a).normalized();
  foot.pixel = a + (c.pixel - a).dot(d) * d;
  for (FeaturePoint* fp : {&c, &foot}) {
    fp->in_image =
        fp->pixel.x() >= -0.5 && fp->pixel.x() <= w_ - 0.5 && fp->pixel.y() >= -0.5 && fp->pixel.y() <= h_ - 0.5;
    if (const auto hit = sensor_.pixel_to_camera(fp->pixel)) {
      fp->camera = hit.point;
      fp->end_effector = sensor_.e_T_c() * hit.point;
      fp->world = gt.w_T_e * fp->end_effector;
    }
  }
}

void Renderer::measurements(GroundTruth& gt) const noexcept {
  const auto to_plane = [this](const Vec2& q, Vec3& p) {
    Hit hit{};
    if (!locate(q.x(), q.y(), seam_s_, hit)) return false;
    p = hit.world;
    return true;
  };
  const Measures m = measure(profile_.measure, to_plane, plane_n_w_, path_.frame(seam_s_).up);
  gt.gap_mm = m.gap_mm;
  gt.width_mm = m.width_mm;
  gt.mismatch_mm = m.mismatch_mm;
  gt.area_mm2 = m.area_mm2;
}

float Renderer::glare_at(const Vec2& px) const noexcept {
  if (!(px.x() > -0.5 && px.x() < w_ - 0.5 && px.y() > -0.5 && px.y() < h_ - 0.5)) return 0;
  const auto u = std::size_t(std::lround(px.x())), v = std::size_t(std::lround(px.y()));
  return float(scene_.optics.gain) * (glow_a_ * glow_row_[v] * glow_col_[u] + halo_a_ * halo_row_[v] * halo_col_[u]);
}

void Renderer::glare_truth(GroundTruth& gt) const noexcept {
  // Less than this many grey levels left below saturation: the stripe cannot be told from the glow.
  constexpr float kHeadroom = 20;
  gt.seam_glare = 0;
  if (!gt.arc_on) return;
  gt.seam_glare = glare_at(gt.seam_point.pixel);
  for (std::size_t i = 0; i < profile_.n_defining; ++i)
    if (glare_at(defining_px_[i]) > 255 - kHeadroom) gt.joint_visible = false;
}

}  // namespace seamtrack::sim
