#include "seamtrack/sim/random_scene.hpp"

#include <cmath>
#include <cstdio>

#include "seamtrack/sim/random.hpp"

namespace seamtrack::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr std::uint64_t kStream = 0x72616e646f6dull;  // "random": the scene draw's stream
constexpr double kPathLength = 400;                   // mm, straight
constexpr JointType kPositives[] = {JointType::v_groove,       JointType::u_groove,  JointType::bevel,
                                    JointType::butt,           JointType::fillet,    JointType::lap,
                                    JointType::outside_corner, JointType::multi_pass};

class Draw {
public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * rng_.uniform(); }
  double log_uniform(double lo, double hi) noexcept { return std::exp(uniform(std::log(lo), std::log(hi))); }
  bool chance(double p) noexcept { return rng_.uniform() < p; }
  int integer(int lo, int hi) noexcept { return lo + int(rng_.uniform() * (hi - lo + 1)); }  // [lo, hi]
  double sign() noexcept { return chance(0.5) ? 1.0 : -1.0; }
  Side side() noexcept { return chance(0.5) ? Side::left : Side::right; }
  // 0 with probability p0, else uniform in [lo, hi].
  double zero_or(double p0, double lo, double hi) noexcept { return chance(p0) ? 0.0 : uniform(lo, hi); }

private:
  SplitMix rng_;
};

JointType draw_type(Draw& d, const RandomSceneOptions& o) {
  if (o.joint) return *o.joint;
  if (d.chance(o.negative_rate)) return d.chance(0.5) ? JointType::flat : JointType::step;
  return kPositives[std::size_t(d.integer(0, int(std::size(kPositives)) - 1))];
}

// High-low: present in a share of the scenes, either sign.
double high_low(Draw& d, double p, double max) {
  if (!d.chance(p)) return 0.0;
  const double sign = d.sign();  // one draw per statement: operand order is unspecified
  return sign * d.uniform(0.2, max);
}

void draw_joint(Draw& d, JointSpec& j) {
  switch (j.type) {
    case JointType::v_groove:
      j.included_angle = d.uniform(40, 100) * kDeg;
      j.depth = d.chance(0.3) ? d.uniform(2.5, 5) : d.uniform(5, 12);  // a share of shallow wide Vs
      j.root_face = d.zero_or(0.5, 0.3, std::min(3.0, j.depth - 1.5));
      j.root_gap = d.zero_or(0.4, 0.3, 3);
      j.mismatch = high_low(d, 0.3, 2);
      break;
    case JointType::u_groove:
      j.depth = d.uniform(6, 16);
      j.root_face = d.zero_or(0.5, 0.3, 3);
      j.wall_angle = d.uniform(0, 20) * kDeg;
      j.root_radius = d.uniform(2, std::min(6.0, j.depth - j.root_face - 0.5));
      j.root_gap = d.zero_or(0.6, 0.3, 2);
      j.mismatch = high_low(d, 0.2, 1.5);
      break;
    case JointType::bevel:
      j.bevel_angle = d.uniform(30, 60) * kDeg;
      j.depth = d.uniform(4, 12);
      j.root_face = d.zero_or(0.5, 0.3, std::min(3.0, j.depth - 1.5));
      j.root_gap = d.zero_or(0.4, 0.3, 3);
      j.square_side = d.side();
      j.mismatch = high_low(d, 0.3, 2);
      break;
    case JointType::butt: {
      j.thickness = d.uniform(3, 12);
      const double mode = d.uniform(0, 1);  // closed 30 %, open 45 %, over a backing 25 %
      j.gap = mode < 0.3 ? 0.0 : d.uniform(0.3, 3);
      j.backing = mode >= 0.75;
      j.seam_line_width = d.uniform(0.1, 0.5);
      j.seam_line_albedo = d.uniform(0.05, 0.35);
      j.mismatch = high_low(d, 0.3, 2);
      break;
    }
    case JointType::fillet:
      j.included_angle = d.uniform(60, 135) * kDeg;
      j.root_gap = d.zero_or(0.5, 0.2, 2);
      j.web_side = d.side();
      j.rotation = d.uniform(-15, 15) * kDeg;
      j.thickness = d.uniform(4, 12);
      break;
    case JointType::lap: {
      j.thickness = d.uniform(1, 6);
      j.upper_side = d.side();
      const double e = d.uniform(0, 1);  // square 50 %, rounded 25 %, sheared 25 %
      j.edge = e < 0.5 ? LapEdge::square : (e < 0.75 ? LapEdge::rounded : LapEdge::sheared);
      j.edge_radius = d.uniform(0.3, std::min(2.0, j.thickness));
      j.edge_angle = d.uniform(5, 25) * kDeg;
      break;
    }
    case JointType::outside_corner:
      j.included_angle = d.uniform(60, 150) * kDeg;
      j.rotation = d.uniform(-15, 15) * kDeg;
      break;
    case JointType::multi_pass:
      j.included_angle = d.uniform(50, 80) * kDeg;
      j.depth = d.uniform(8, 14);
      j.root_face = d.zero_or(0.5, 0.3, 2);
      j.root_gap = d.zero_or(0.5, 0.3, 2);
      j.bead_count = d.integer(1, 3);
      j.bead_fill = d.uniform(1.5, j.depth - j.root_face - 2);
      j.bead_crown = d.uniform(0.3, 1.2);
      break;
    case JointType::flat: break;
    case JointType::step:
      j.height = d.uniform(2, 10);
      j.width = d.uniform(6, 30);
      break;
  }
}

void draw_optics(Draw& d, OpticsSpec& o, RandomDraw& r) {
  o.fwhm_px = r.fwhm_px = d.uniform(3, 12);
  o.skew = r.skew = d.uniform(0.8, 2.0);
  o.speckle = d.uniform(0, 0.3);
  o.peak = 220 * d.uniform(0.5, 1.5);  // surface albedo x laser power; above 255 saturates
  o.read_noise = d.uniform(0.5, 3);
  o.shot_noise = d.uniform(0, 0.4);
  o.background = d.uniform(0, 15);
  o.black_level = d.uniform(0, 6);
  o.defocus_px_per_mm = d.uniform(0, 0.15);  // small: fwhm_px stays the width the frame shows
  o.blur_px = d.uniform(0, 0.5);
  if (d.chance(0.25)) {
    o.ghost_ratio = d.uniform(0.02, 0.1);
    const double sign = d.sign();
    o.ghost_offset_px = sign * d.uniform(12, 20);
  }
}

void draw_disturbances(Draw& d, double s0, Disturbances& w, RandomDraw& r) {
  if ((r.arc = d.chance(0.5))) {
    auto& a = w.arc;
    a.enabled = true;
    if ((r.arc_beside = d.chance(0.4))) {
      const double sign = d.sign();
      a.lateral = sign * d.uniform(4, 20);
      a.behind = d.uniform(0, 20);
    } else {
      a.behind = d.uniform(2, 30);
    }
    a.intensity = r.arc_intensity = d.log_uniform(150, 2000);
    a.radius = d.uniform(1, 4);
    a.halo_radius = d.uniform(6, 25);
    a.halo_intensity = d.uniform(10, 150);
    a.flicker = d.uniform(0, 0.4);
  }
  if ((r.spatter = d.chance(0.35))) {
    w.spatter = {true, d.integer(5, 40), d.uniform(6, 40), d.uniform(150, 500)};
  }
  if ((r.smoke = d.chance(0.3))) w.smoke = {true, d.uniform(0.1, 0.6), d.uniform(5, 50)};
  if ((r.reflection = d.chance(0.4))) w.reflection = {true, d.uniform(0.1, 0.5)};
  if ((r.dropout = d.chance(0.3))) w.dropout = {true, d.integer(1, 3), d.uniform(10, 80), d.uniform(0, 0.3)};
  if ((r.dirt = d.chance(0.25))) {
    w.dirt.enabled = true;
    w.dirt.patches_per_m = 0;  // only the patches in view
    for (int i = 0, n = d.integer(1, 3); i < n; ++i) {
      const double ds0 = d.uniform(2, 10), ds1 = d.uniform(2, 10), y = d.uniform(-20, 20), wy = d.uniform(1, 10);
      w.dirt.patches.push_back({s0 - ds0, s0 + ds1, y - wy / 2, y + wy / 2, d.uniform(0.05, 0.5)});
    }
  }
  if ((r.scrap = d.chance(0.05))) {
    auto& s = w.scrap;
    s.enabled = true;
    s.length = d.uniform(3, 10);
    s.at = s0 - s.length / 2;  // in view
    s.width = d.uniform(2, 6);
    s.height = d.uniform(1, 4);
    s.lateral = d.uniform(-10, 10);
  }
}

}  // namespace

RandomScene draw_random_scene(std::uint64_t set_seed, std::uint64_t index, const RandomSceneOptions& options) {
  Draw d(mix(mix(set_seed, kStream), index));
  RandomScene out;
  Scene& s = out.scene;
  RandomDraw& r = out.draw;
  r.set_seed = set_seed;
  r.index = index;
  char name[64];
  std::snprintf(name, sizeof name, "random-%llu-%llu", static_cast<unsigned long long>(set_seed),
                static_cast<unsigned long long>(index));
  s.name = name;
  s.source = "random";
  s.seed = mix(set_seed, index);
  s.frames = 1;
  s.joint.type = r.joint = draw_type(d, options);
  r.family = std::string(family(r.joint));
  draw_joint(d, s.joint);
  s.path.segments = {{kPathLength, 0.0}};
  s.motion.speed = 0;
  s.motion.start = d.uniform(40, kPathLength - 40);
  r.standoff_mm = d.uniform(-8, 8);
  r.lateral_mm = d.uniform(-6, 6);
  r.tilt_deg = d.uniform(-15, 15);
  r.roll_deg = d.uniform(-15, 15);
  s.motion.offset = {0, r.lateral_mm, r.standoff_mm};               // [along, left, up]
  s.motion.offset_rpy = {r.roll_deg * kDeg, r.tilt_deg * kDeg, 0};  // about [along, left, up]
  draw_optics(d, s.optics, r);
  if (options.disturbances) draw_disturbances(d, s.motion.start, s.disturbances, r);
  char note[256];
  std::snprintf(note, sizeof note,
                "random scene %s: %s (%s), fwhm %.2f px, skew %.2f, tilt %.1f deg, roll %.1f deg, stand-off %.1f mm, "
                "lateral %.1f mm, arc %.0f%s",
                name, std::string(to_string(r.joint)).c_str(), r.family.c_str(), r.fwhm_px, r.skew, r.tilt_deg,
                r.roll_deg, r.standoff_mm, r.lateral_mm, r.arc_intensity, r.disturbed() ? ", disturbed" : "");
  s.notes.emplace_back(note);
  return out;
}

}  // namespace seamtrack::sim
