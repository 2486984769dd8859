#include "seamtrack/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "seamtrack/common/error.hpp"
#include "seamtrack/geometry/pose.hpp"
#include "seamtrack/sim/random.hpp"

namespace seamtrack::sim {

using geometry::Pose;
using geometry::Vec2;
using geometry::Vec3;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kMaxSamples = 16384;
constexpr std::size_t kNoiseTable = std::size_t(1) << 18;
constexpr double kFwhmPerSigma = 2.3548200450309493;
// Cross-section coordinates (right, up) of a world point in a seam frame.
Vec2 local(const SeamFrame& f, const Vec3& p) noexcept {
  const Vec3 d = p - f.origin;
  return {-d.dot(f.left), d.dot(f.up)};
}
Vec2 segment_normal(const ProfileSegment& s) noexcept {
  const Vec2 e = (s.b - s.a).normalized();
  return {-e.y(), e.x()};  // pieces run left to right, so this points out of the material
}
}  // namespace

std::string_view to_string(RenderStatus s) noexcept {
  switch (s) {
    case RenderStatus::ok: return "ok";
    case RenderStatus::no_seam_crossing: return "the laser plane does not cross the seam near the sensor";
    case RenderStatus::bad_pose: return "w_T_e is not a finite rigid transform";
    case RenderStatus::bad_image: return "image view does not match the sensor image size";
  }
  return "unknown";
}

Renderer::Renderer(Scene scene) : scene_(std::move(scene)) {
  sensor_ = scene_.sensor.model();
  path_ = SeamPath(scene_.path);
  w_ = scene_.sensor.width;
  h_ = scene_.sensor.height;

  // The nominal seam frame in E: the seam point is where the image centre's ray meets
  // the laser plane, the seam crosses the plane along its normal (travelling away
  // from the camera), and "up" points back towards the camera within the plane.
  const auto hit = sensor_.pixel_to_end_effector({(w_ - 1) / 2.0, (h_ - 1) / 2.0});
  if (!hit) throw Error("sim: the image centre does not see the laser plane in front of the camera");
  const Vec3 p = hit.point, cam = sensor_.e_T_c().translation();
  Vec3 t = (sensor_.e_T_c().linear() * sensor_.plane().normal()).normalized();
  if (t.dot(p - cam) < 0) t = -t;
  Vec3 up = cam - p;
  up = (up - up.dot(t) * t).normalized();
  geometry::Mat3 r;
  r.col(0) = t;
  r.col(1) = up.cross(t);
  r.col(2) = up;
  e_T_seam_ = geometry::make_pose(r, p);
  const Vec3 p_c = sensor_.e_T_c().inverse() * p;
  nominal_depth_ = p_c.z();
  // Default laser source: the foot of the camera centre on the laser plane.
  const Vec3 n = sensor_.plane().normal();
  laser_c_ = scene_.optics.laser_origin_set ? scene_.optics.laser_origin_c : Vec3(-n / n.squaredNorm());
  // Which way is "further from the sensor" in the image (the skewed tail's side).
  const auto v0 = sensor_.end_effector_to_pixel(p), v1 = sensor_.end_effector_to_pixel(p - up);
  if (v0 && v1 && (*v1 - *v0).squaredNorm() > 0) far_dir_ = (*v1 - *v0).normalized();
  far_is_down_ = far_dir_.y() >= 0;

  samples_.resize(kMaxSamples);
  reflected_.resize(kMaxSamples);
  light_.assign(std::size_t(w_) * std::size_t(h_), 0.0f);
  clean_v_.assign(std::size_t(w_), 0.0f);
  glow_col_.assign(std::size_t(w_), 0.0f);
  row_.assign(std::size_t(w_), 0.0f);
  ramp_.resize(std::size_t(w_));
  for (int u = 0; u < w_; ++u) ramp_[std::size_t(u)] = float(scene_.optics.gradient_u * (u - w_ / 2.0));
  halo_col_.assign(std::size_t(w_), 0.0f);
  glow_row_.assign(std::size_t(h_), 0.0f);
  halo_row_.assign(std::size_t(h_), 0.0f);
  noise_.resize(kNoiseTable);
  speckle_.resize(kSpeckleTable);
  SplitMix rng(scene_.seed ^ 0x6e6f697365ull);
  for (std::size_t i = 0; i < kNoiseTable; i += 2) {
    const auto [a, b] = rng.gaussian_pair();
    noise_[i] = float(a);
    noise_[i + 1] = float(b);
  }
  // Speckle: a small table (stays in cache) of 1 + c n, n ~ N(0, 1), cut at 0.
  for (std::size_t i = 0; i < kSpeckleTable; ++i)
    speckle_[i] = std::max(0.0f, 1.0f + float(scene_.optics.speckle) * noise_[(i * 7919) & (kNoiseTable - 1)]);
}

GroundTruth Renderer::make_ground_truth() const {
  GroundTruth gt;
  gt.centre_v.assign(std::size_t(w_), float(kNaN));
  gt.centre_intensity.assign(std::size_t(w_), 0.0f);
  gt.crossings.assign(std::size_t(w_), 0);
  return gt;
}

Pose Renderer::pose_on_seam(double s) const noexcept {
  const auto& m = scene_.motion;
  Pose offset = geometry::pose_from_xyz_rpy(m.offset, m.offset_rpy);
  return path_.frame(s).pose() * offset * e_T_seam_.inverse();
}

Pose Renderer::pose_at(double t) const noexcept {
  const auto& m = scene_.motion;
  const double s = m.start + m.speed * t;
  SeamFrame f = path_.frame(m.taught == TaughtPath::follow ? s : m.start);
  if (m.taught == TaughtPath::straight) f.origin += (s - m.start) * f.tangent;
  f.origin += m.lateral_rate * t * f.left;
  return f.pose() * geometry::pose_from_xyz_rpy(m.offset, m.offset_rpy) * e_T_seam_.inverse();
}

double Renderer::find_crossing(double s) const noexcept {
  for (int i = 0; i < 40; ++i) {
    const SeamFrame f = path_.frame(s);
    const double g = plane_n_w_.dot(f.origin) + plane_d_w_;
    const double slope = plane_n_w_.dot(f.tangent);
    if (std::abs(g) < 1e-10) return s;
    if (std::abs(slope) < 0.05) return kNaN;  // seam (nearly) inside the laser plane
    s -= std::clamp(g / slope, -50.0, 50.0);
  }
  return kNaN;
}

bool Renderer::locate(double y, double z, double s0, Hit& hit) const noexcept {
  // Secant on the plane residual along the seam, started with the crossing's slope.
  double h0 = plane_n_w_.dot(path_.frame(s0).point(y, z)) + plane_d_w_;
  double s1 = s0 - h0 / plane_slope_;
  for (int i = 0; i < 16; ++i) {
    const SeamFrame f = path_.frame(s1);
    const Vec3 p = f.point(y, z);
    const double h1 = plane_n_w_.dot(p) + plane_d_w_;
    if (std::abs(h1) < 1e-9) {
      hit = {s1, p, f};
      return true;
    }
    const double den = h1 - h0;
    const double s2 = den != 0 ? s1 - h1 * (s1 - s0) / den : s1 - h1 / plane_slope_;
    s0 = s1, h0 = h1, s1 = s2;
    if (!std::isfinite(s1)) return false;
  }
  return false;
}

bool Renderer::far_outside(const Vec2& px) const noexcept {
  return px.x() < -60 || px.x() > w_ + 60 || px.y() < -60 || px.y() > h_ + 60;
}

bool Renderer::sees(const Profile& p, const Hit& hit, double y, double z, std::size_t seg, bool laser) const noexcept {
  const SeamFrame& f = hit.frame;
  const Vec3 eye = laser ? Vec3(w_T_c_ * laser_c_) : Vec3(w_T_c_.translation());
  if (seg < p.size) {
    const Vec2 n2 = segment_normal(p.segments[seg]);
    const Vec3 n3 = n2.x() * f.right() + n2.y() * f.up;
    if (n3.dot(eye - hit.world) <= 0) return false;
  }
  return !p.blocked({y, z}, local(f, eye), seg);
}

double Renderer::dirt_factor(double s, double y) const noexcept {
  const auto& d = scene_.disturbances.dirt;
  if (!d.enabled) return 1.0;
  double f = 1.0;
  for (const auto& patch : d.patches)
    if (s >= patch.s0 && s <= patch.s1 && y >= patch.y0 && y <= patch.y1) f = std::min(f, patch.reflectance);
  return f;
}

void Renderer::sample_profile(const Profile& p) noexcept {
  const auto& o = scene_.optics;
  const double kx = sensor_.camera().intrinsics().kx;
  // ~0.6 px apart at the nominal distance: planar faces project to straight lines, so
  // the centre line is exact between samples; beads bring their own vertices.
  const double step = 0.6 * nominal_depth_ / kx;
  const double sigma0 = o.fwhm_px / kFwhmPerSigma;
  const double atten = scene_.disturbances.smoke.enabled ? 1.0 - scene_.disturbances.smoke.density : 1.0;
  const Vec3 laser_w = w_T_c_ * laser_c_;
  const double r0 = (laser_c_ - sensor_.e_T_c().inverse() * e_T_seam_.translation()).norm();
  n_samples_ = 0;
  double s_guess = seam_s_;
  for (std::size_t i = 0; i < p.size; ++i) {
    const auto& seg = p.segments[i];
    const double len = (seg.b - seg.a).norm();
    const int n = std::max(1, int(std::ceil(len / step)));
    const Vec2 n2 = segment_normal(seg);
    for (int k = 0; k <= n; ++k) {
      // Every segment's end is sampled (the next segment repeats it): when the next
      // face is unseen, the run must still end exactly at the corner.
      // Far outside the image: stride ahead (the projection moves < 1 px per step).
      if (k > 0 && k < n - 8 && n_samples_ > 0 && far_outside(samples_[n_samples_ - 1].pixel) &&
          samples_[n_samples_ - 1].segment == i)
        k += 7;
      if (n_samples_ >= samples_.size()) return;
      const Vec2 q = seg.a + (seg.b - seg.a) * (double(k) / n);
      Sample& sm = samples_[n_samples_++];
      sm.segment = std::uint16_t(i);
      sm.ok = false;
      sm.pixel = Vec2(-1e9, -1e9);
      sm.profile = q;
      Hit hit{};
      if (!locate(q.x(), q.y(), s_guess, hit)) continue;
      s_guess = hit.s;
      sm.s = hit.s;
      sm.world = hit.world;
      const Vec3 pc = c_T_w_ * hit.world;
      const auto px = sensor_.camera().project(pc);
      if (!px) continue;
      sm.pixel = *px;
      if (px->x() < -8 || px->x() > w_ + 8 || px->y() < -8 || px->y() > h_ + 8) continue;
      if (!sees(p, hit, q.x(), q.y(), i, true) || !sees(p, hit, q.x(), q.y(), i, false)) continue;
      const SeamFrame& f = hit.frame;
      const Vec3 n3 = n2.x() * f.right() + n2.y() * f.up;
      const Vec3 to_laser = laser_w - hit.world;
      const double r = to_laser.norm();
      const double incidence = n3.dot(to_laser) / r;
      sm.intensity = float(o.peak * seg.albedo * dirt_factor(hit.s, q.x()) * incidence * (r0 / r) * atten);
      const double dz = o.defocus_px_per_mm * (pc.z() - nominal_depth_ - o.focus_offset);
      sm.sigma = float(std::sqrt(sigma0 * sigma0 + dz * dz + o.blur_px * o.blur_px));
      sm.ok = true;
    }
  }
}

void Renderer::add_reflections(const Profile& p) noexcept {
  // The camera sees the stripe mirrored in the shiny groove walls: for a wall A and a
  // lit stripe point Q, the mirror point M on A lies on the line from the camera's
  // mirror image C' (across A's plane) to Q. M is imaged where A is, off the stripe,
  // as a second, dimmer stripe (the reflections of the chapter's Fig. 7b).
  n_reflected_ = 0;
  const auto& rs = scene_.disturbances.reflection;
  if (!rs.enabled) return;
  const Vec3 cam_w = w_T_c_.translation();
  const Vec2 cam2 = local(path_.frame(seam_s_), cam_w);  // for a quick 2-D rejection
  for (std::size_t a = 0; a < p.size; ++a) {
    const auto& mirror = p.segments[a];
    const Vec2 e = mirror.b - mirror.a;
    if (!mirror.specular || e.norm() < 1.0) continue;  // bead facets are too small to mirror a stripe
    const Vec2 n2 = segment_normal(mirror);
    for (std::size_t i = 0; i < n_samples_ && n_reflected_ < reflected_.size(); ++i) {
      const Sample& q = samples_[i];
      Sample& out = reflected_[n_reflected_++];
      out.ok = false;
      out.segment = std::uint16_t(p.size + a);
      if (!q.ok || q.segment == a) continue;
      // In the cross-section first (exact for a straight seam): Q in front of A, and the
      // line from the mirrored camera to Q crossing A inside its extent.
      if ((q.profile - mirror.a).dot(n2) <= 0) continue;
      const Vec2 c2 = cam2 - 2 * (cam2 - mirror.a).dot(n2) * n2;
      const double d0 = (c2 - mirror.a).dot(n2), d1 = (q.profile - mirror.a).dot(n2);
      const double tc = (c2 + (q.profile - c2) * (d0 / (d0 - d1)) - mirror.a).dot(e) / e.squaredNorm();
      if (!(tc > -0.05 && tc < 1.05)) continue;
      const SeamFrame f = path_.frame(q.s);
      const Vec3 n3 = n2.x() * f.right() + n2.y() * f.up;
      const Vec3 a3 = f.point(mirror.a.x(), mirror.a.y());
      if ((cam_w - a3).dot(n3) <= 0 || (q.world - a3).dot(n3) <= 0) continue;  // both in front of the mirror
      const Vec3 cm = cam_w - 2 * (cam_w - a3).dot(n3) * n3;
      const double den = (q.world - cm).dot(n3);
      if (den == 0) continue;
      const Vec3 m = cm + ((a3 - cm).dot(n3) / den) * (q.world - cm);
      const Vec2 m2 = local(f, m);
      const double t = (m2 - mirror.a).dot(e) / e.squaredNorm();
      if (t <= 0.02 || t >= 0.98) continue;
      if (p.blocked(m2, local(f, cam_w), a) || p.blocked(m2, local(f, q.world), a)) continue;
      const auto px = sensor_.camera().project(c_T_w_ * m);
      if (!px || far_outside(*px)) continue;
      out.pixel = *px;
      out.world = m;
      out.s = q.s;
      out.sigma = q.sigma * 1.4f;  // a rough mirror blurs
      out.intensity = float(q.intensity * rs.ratio);
      out.ok = true;
    }
    if (n_reflected_ < reflected_.size()) reflected_[n_reflected_++].ok = false;  // ends this mirror's run
  }
}

// Consecutive usable samples of one piece, close together in the image, form the stripe.
static bool joined(const auto& a, const auto& b, const Profile& p) noexcept {
  if (!a.ok || !b.ok) return false;
  const std::size_t sa = a.segment % p.size, sb = b.segment % p.size;
  if (sa < p.size && sb < p.size && p.segments[sa].piece != p.segments[sb].piece) return false;
  return (a.pixel - b.pixel).squaredNorm() < 16.0;
}

void Renderer::ground_truth_line(GroundTruth& gt) noexcept {
  std::fill(gt.centre_v.begin(), gt.centre_v.end(), float(kNaN));
  std::fill(gt.centre_intensity.begin(), gt.centre_intensity.end(), 0.0f);
  std::fill(gt.crossings.begin(), gt.crossings.end(), std::uint8_t(0));
  std::fill(clean_v_.begin(), clean_v_.end(), float(kNaN));
  const std::uint16_t scrap_piece =
      scene_.disturbances.scrap.enabled && gt.scrap_in_view ? profile_.pieces - 1 : 0xffff;
  for (std::size_t i = 0; i + 1 < n_samples_; ++i) {
    const Sample &a = samples_[i], &b = samples_[i + 1];
    const auto& sa = profile_.segments[a.segment];
    const bool same_piece = sa.piece == profile_.segments[b.segment].piece;
    const double du = b.pixel.x() - a.pixel.x();
    if (!same_piece || du == 0 || far_outside(a.pixel) || far_outside(b.pixel)) continue;
    const int u0 = int(std::floor(std::min(a.pixel.x(), b.pixel.x()))) + 1;
    const int u1 = int(std::floor(std::max(a.pixel.x(), b.pixel.x())));
    for (int u = std::max(u0, 0); u <= std::min(u1, w_ - 1); ++u) {
      const double t = (u - a.pixel.x()) / du;
      const double v = a.pixel.y() + t * (b.pixel.y() - a.pixel.y());
      // The clean geometric profile (no visibility, no scrap) for (32).
      if (sa.piece != scrap_piece && std::isnan(clean_v_[std::size_t(u)])) clean_v_[std::size_t(u)] = float(v);
      if (!joined(a, b, profile_)) continue;
      const float in = float(a.intensity + t * (b.intensity - a.intensity));
      auto& c = gt.crossings[std::size_t(u)];
      if (c < 255) ++c;
      if (in > gt.centre_intensity[std::size_t(u)]) {
        gt.centre_intensity[std::size_t(u)] = in;
        gt.centre_v[std::size_t(u)] = float(v);
      }
    }
  }
}

void Renderer::draw_samples(std::span<const Sample> s, float scale, float dv) noexcept {
  // Two samples at one point: a corner, between faces or pieces.
  auto meets = [](const Sample& a, const Sample& b) { return a.ok && b.ok && (a.pixel - b.pixel).squaredNorm() < 1.0; };
  // Brighter than the face it turns onto by more than this: the step is blurred.
  constexpr double kStep = 0.9;
  const double same_direction = std::cos(10 * M_PI / 180);  // faces within 10 deg in the image go on
  auto step = [&](const Sample& a, const Sample& b) { return meets(a, b) && b.intensity < kStep * a.intensity; };
  for (std::size_t i = 0; i < s.size();) {
    if (!s[i].ok) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < s.size() && joined(s[j], s[j + 1], profile_) && !step(s[j], s[j + 1]) && !step(s[j + 1], s[j])) ++j;
    // The image direction leaving sample k towards k + step (the first sample apart from it).
    auto heading = [&](std::size_t k, int dir) {
      for (std::size_t m = k + std::size_t(dir); m < s.size() && s[m].ok; m += std::size_t(dir)) {
        const Vec2 d = s[m].pixel - s[k].pixel;
        if (d.squaredNorm() > 0.25) return Vec2(d.normalized());
      }
      return Vec2(Vec2::Zero());
    };
    // The end fades to the next face's level only where that face goes on in the
    // run's direction; where it turns (a groove's edge or root), the run's light ends
    // like a blurred half-line and the next face draws its own: a tail at the next
    // face's level along this run's direction would be a stripe where there is none.
    auto level = [&](std::size_t end, bool has_next, std::size_t next, int out) {
      if (!has_next || !meets(s[end], s[next])) return 0.0;
      const Vec2 back = heading(end, -out), on = heading(next, out);
      if (back.squaredNorm() > 0 && on.squaredNorm() > 0 && -back.dot(on) < same_direction) return 0.0;
      return std::min(1.0, double(s[next].intensity) / std::max(1e-6, double(s[end].intensity)));
    };
    double lv[2] = {level(i, i > 0, i - 1, -1), level(j, j + 1 < s.size(), j + 1, 1)};
    for (double& l : lv) l = l >= kStep ? 1.0 : l;
    draw_run(s.subspan(i, j - i + 1), scale, dv, lv);
    i = j + 1;
  }
}

void Renderer::draw_disturbances(std::uint64_t seed, GroundTruth& gt) noexcept {
  const auto& d = scene_.disturbances;
  SplitMix rng(seed ^ 0x617263ull);
  glow_a_ = halo_a_ = 0;
  veil_ = d.smoke.enabled ? float(d.smoke.density * d.smoke.veil) : 0.0f;
  Vec2 arc_px((w_ - 1) / 2.0, (h_ - 1) / 2.0);
  bool arc_seen = false;
  if (d.arc.enabled) {
    // The torch sits on the seam `behind` mm back; its arc burns at the root.
    const double s_arc = seam_s_ - d.arc.behind;
    const SeamFrame f = path_.frame(s_arc);
    const Vec2 root =
        profile_.has_feature[std::size_t(Feature::root)] ? profile_.feature[std::size_t(Feature::root)] : Vec2::Zero();
    const Vec3 pc = c_T_w_ * f.point(root.x() + d.arc.lateral, root.y());
    if (auto px = sensor_.camera().project(pc)) {
      arc_px = *px;
      arc_seen = true;
      const double kx = sensor_.camera().intrinsics().kx;
      const double rc = d.arc.radius * kx / pc.z(), rh = d.arc.halo_radius * kx / pc.z();
      const double flicker = 1 + d.arc.flicker * (2 * rng.uniform() - 1);
      glow_a_ = float(d.arc.intensity * flicker);
      halo_a_ = float(d.arc.halo_intensity * flicker);
      for (int u = 0; u < w_; ++u) {
        const double x = u - px->x();
        glow_col_[std::size_t(u)] = float(std::exp(-0.5 * x * x / (rc * rc)));
        halo_col_[std::size_t(u)] = float(std::exp(-0.5 * x * x / (rh * rh)));
      }
      for (int v = 0; v < h_; ++v) {
        const double y = v - px->y();
        glow_row_[std::size_t(v)] = float(std::exp(-0.5 * y * y / (rc * rc)));
        halo_row_[std::size_t(v)] = float(std::exp(-0.5 * y * y / (rh * rh)));
      }
      gt.arc_on = true;
    }
  }
  if (d.spatter.enabled) {
    // Droplets fly out of the arc; each is a streak (motion blur within the exposure).
    const int n = int(d.spatter.count * (0.5 + rng.uniform()));
    const double spread = 0.35 * std::min(w_, h_);
    for (int i = 0; i < n; ++i) {
      const double ang = 2 * M_PI * rng.uniform();
      const Vec2 dir(std::cos(ang), std::sin(ang));
      // One draw per statement: argument order is unspecified, and the frames must not
      // depend on the compiler (v first, as GCC evaluates the arguments).
      Vec2 start;
      if (arc_seen) {
        start = arc_px + dir * spread * rng.uniform();
      } else {
        const double v = h_ * rng.uniform();
        start = Vec2(w_ * rng.uniform(), v);
      }
      const double len = d.spatter.length_px * (0.3 + 1.4 * rng.uniform());
      const double peak = d.spatter.intensity * (0.5 + rng.uniform());
      const double bend = 0.02 * (2 * rng.uniform() - 1);
      Vec2 p = start, dd = dir;
      for (double t = 0; t < len; t += 0.5) {
        draw_disc(p, std::hypot(0.7, scene_.optics.blur_px), peak * (1 - 0.5 * t / len));
        dd = (dd + bend * Vec2(-dd.y(), dd.x())).normalized();
        p += 0.5 * dd;
      }
    }
  }
}

// Rounds and clips a row to 8 bits (the sensor saturates at 255). The compiler does
// not vectorise the float clamp under IEEE rules, so SSE2 does it explicitly.
static void to_grey(const float* acc, std::uint8_t* row, std::size_t w) noexcept {
  std::size_t u = 0;
#if defined(__SSE2__)
  const __m128 lo = _mm_setzero_ps(), hi = _mm_set1_ps(255.0f);
  for (; u + 16 <= w; u += 16) {
    __m128i q[4];
    for (int k = 0; k < 4; ++k)
      q[k] = _mm_cvtps_epi32(_mm_min_ps(_mm_max_ps(_mm_loadu_ps(acc + u + 4 * std::size_t(k)), lo), hi));
    const __m128i a = _mm_packs_epi32(q[0], q[1]), b = _mm_packs_epi32(q[2], q[3]);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(row + u), _mm_packus_epi16(a, b));
  }
#endif
  for (; u < w; ++u) {
    const float x = acc[u] > 0.0f ? acc[u] : 0.0f;
    row[u] = std::uint8_t(std::lrint(x < 255.0f ? x : 255.0f));
  }
}

void Renderer::compose(std::uint64_t seed, common::MutableImageView out) noexcept {
  const auto& o = scene_.optics;
  SplitMix rng(seed ^ 0x636f6d70ull);
  const bool noisy = o.shot_noise > 0 || o.read_noise > 0, glow = glow_a_ > 0 || halo_a_ > 0;
  const float shot = float(o.shot_noise), read = float(o.read_noise), gain = float(o.gain);
  const std::size_t w = std::size_t(w_);
  float* acc = row_.data();
  // Straight loops over one row each, so the compiler vectorises them.
  for (int v = 0; v < h_; ++v) {
    const float base = float(o.background + o.gradient_v * (v - h_ / 2.0) - o.black_level) + gain * veil_;
    const float* light = light_.data() + std::size_t(v) * w;
    for (std::size_t u = 0; u < w; ++u) acc[u] = base + ramp_[u] + gain * light[u];
    if (glow) {
      const float gr = gain * glow_a_ * glow_row_[std::size_t(v)], hr = gain * halo_a_ * halo_row_[std::size_t(v)];
      for (std::size_t u = 0; u < w; ++u) acc[u] += gr * glow_col_[u] + hr * halo_col_[u];
    }
    if (noisy) {
      const float* n1 = noise_.data() + (rng.next() & (kNoiseTable - 1 - 2 * w));
      const float* n2 = n1 + w;
      for (std::size_t u = 0; u < w; ++u) acc[u] += std::sqrt(std::max(acc[u], 0.0f) * shot) * n1[u] + read * n2[u];
    }
    to_grey(acc, out.data + v * out.stride, w);
  }
}

RenderStatus Renderer::render(const Pose& w_T_e, std::uint64_t frame, common::MutableImageView out,
                              GroundTruth& gt) noexcept {
  if (out.width != w_ || out.height != h_ || !out.data || out.stride < w_ || gt.centre_v.size() != std::size_t(w_))
    return RenderStatus::bad_image;
  if (!w_T_e.matrix().allFinite() || geometry::check_rotation(w_T_e.linear()).orthonormality_error > 1e-6)
    return RenderStatus::bad_pose;
  gt.frame = frame;
  gt.w_T_e = w_T_e;
  gt.arc_on = gt.scrap_in_view = gt.joint_visible = false;
  gt.n_dropouts = 0;
  gt.seam_glare = 0;
  for (auto& f : gt.features) f = FeaturePoint{};
  gt.seam_point = FeaturePoint{};
  gt.joint = scene_.joint.type;
  gt.gap_mm = gt.width_mm = gt.mismatch_mm = gt.area_mm2 = kNaN;
  std::fill(light_.begin(), light_.end(), 0.0f);
  const std::uint64_t seed = mix(scene_.seed, frame);
  speckle_seed_ = std::uint32_t(seed);

  w_T_c_ = w_T_e * sensor_.e_T_c();
  c_T_w_ = w_T_c_.inverse();
  // The laser plane in the world: n_c . p_c + 1 = 0 with p_c = c_T_w p.
  const Vec3 n_c = sensor_.plane().normal();
  const double scale = 1.0 / n_c.norm();
  plane_n_w_ = (c_T_w_.linear().transpose() * n_c) * scale;
  plane_d_w_ = (n_c.dot(c_T_w_.translation()) + 1.0) * scale;
  // Where the seam crosses the laser plane, nearest to the nominal view.
  const Vec3 nominal = w_T_e * e_T_seam_.translation();
  seam_s_ = find_crossing(path_.nearest(nominal));
  const RenderStatus status = std::isnan(seam_s_) ? RenderStatus::no_seam_crossing : RenderStatus::ok;
  if (status == RenderStatus::ok) {
    gt.seam_s = seam_s_;
    plane_slope_ = plane_n_w_.dot(path_.frame(seam_s_).tangent);
    build_profile(scene_.joint, scene_.disturbances.scrap, seam_s_, profile_);
    const auto& sc = scene_.disturbances.scrap;
    gt.scrap_in_view = sc.enabled && seam_s_ >= sc.at && seam_s_ <= sc.at + sc.length;
    sample_profile(profile_);
    add_reflections(profile_);
    ground_truth_line(gt);
    for (std::size_t k = 0; k < kFeatureCount; ++k) fill_feature(profile_, Feature(k), gt.features[k]);
    geometric_centre(gt);
    gt.seam_feature = profile_.seam_feature;
    gt.seam_point = gt.features[std::size_t(profile_.seam_feature)];
    measurements(gt);
    joint_visibility(gt);
    const std::span<const Sample> direct(samples_.data(), n_samples_);
    if (scene_.optics.ghost_ratio > 0)
      draw_samples(direct, float(scene_.optics.ghost_ratio), float(scene_.optics.ghost_offset_px));
    if (n_reflected_ > 0) draw_samples({reflected_.data(), n_reflected_}, 1.0f, 0.0f);
    draw_samples(direct, 1.0f, 0.0f);
    draw_dropouts(seed, gt);
  } else {
    std::fill(gt.centre_v.begin(), gt.centre_v.end(), float(kNaN));
    std::fill(gt.centre_intensity.begin(), gt.centre_intensity.end(), 0.0f);
    std::fill(gt.crossings.begin(), gt.crossings.end(), std::uint8_t(0));
  }
  draw_disturbances(seed, gt);
  if (status == RenderStatus::ok) glare_truth(gt);
  compose(seed, out);
  return status;
}

RenderStatus Renderer::render_frame(std::uint64_t k, common::MutableImageView out, GroundTruth& gt) noexcept {
  const double t = double(k) / scene_.motion.fps;
  const RenderStatus s = render(pose_at(t), k, out, gt);
  gt.time = t;
  return s;
}

}  // namespace seamtrack::sim
