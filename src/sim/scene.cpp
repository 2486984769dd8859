#include "seamtrack/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "seamtrack/config/node.hpp"
#include "seamtrack/config/sensor_config.hpp"
#include "seamtrack/sim/random.hpp"

namespace seamtrack::sim {

using config::Node;

namespace {
constexpr double kDeg = M_PI / 180.0;

double in(const Node& parent, std::string_view key, double lo, double hi, double fallback) {
  auto n = parent.find(key);
  return n && !n->is_null() ? n->number_in(lo, hi) : fallback;
}

geometry::Vec3 vec3(const Node& n) {
  n.expect_sequence(3);
  return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
}

// A disturbance section switches it on unless it says `enabled: false`.
bool enabled(const std::optional<Node>& n) { return n && (n->is_null() || n->get<bool>("enabled", true)); }

JointType joint_type(const Node& n) {
  const std::string t = n.as<std::string>();
  std::string names;
  for (JointType j : kJointTypes) {
    if (t == to_string(j)) return j;
    names += (names.empty() ? "" : ", ") + std::string(to_string(j));
  }
  n.fail("unknown joint type (expected one of: " + names + ")");
}

Side side(const Node& n) {
  const std::string s = n.as<std::string>();
  if (s == "left") return Side::left;
  if (s == "right") return Side::right;
  n.fail("expected left or right");
}

LapEdge lap_edge(const Node& n) {
  const std::string s = n.as<std::string>();
  for (LapEdge e : {LapEdge::square, LapEdge::rounded, LapEdge::sheared})
    if (s == to_string(e)) return e;
  n.fail("expected square, rounded or sheared");
}

// Keys that shape one family only: given for another, they fail (they would be ignored).
struct FamilyKey {
  std::string_view key;
  std::initializer_list<JointType> types;
  std::string_view what;
};
void check_family_keys(const Node& n, JointType type) {
  static const FamilyKey family_keys[] = {
      {"bevel_angle_deg", {JointType::bevel}, "a bevel joint"},
      {"square_side", {JointType::bevel}, "a bevel joint"},
      {"root_radius", {JointType::u_groove}, "a u_groove joint"},
      {"wall_angle_deg", {JointType::u_groove}, "a u_groove joint"},
      {"seam_line", {JointType::butt}, "a butt joint"},
      {"backing", {JointType::butt}, "a butt joint"},
      {"web_side", {JointType::fillet}, "a fillet joint"},
      {"rotation_deg", {JointType::fillet, JointType::outside_corner}, "a fillet or outside_corner joint"},
      {"upper_side", {JointType::lap}, "a lap joint"},
      {"edge", {JointType::lap}, "a lap joint"},
  };
  for (const auto& k : family_keys)
    if (auto v = n.find(k.key); v && std::find(k.types.begin(), k.types.end(), type) == k.types.end())
      v->fail("applies to " + std::string(k.what) + " only");
}

void parse_lap_edge(const Node& e, JointSpec& j) {
  // edge: square | {type: rounded, radius: R} | {type: sheared, angle_deg: A}
  if (!e.is_map()) {
    j.edge = lap_edge(e);
    return;
  }
  e.allow_only({"type", "radius", "angle_deg"});
  j.edge = lap_edge(e.at("type"));
  if (auto r = e.find("radius")) {
    if (j.edge != LapEdge::rounded) r->fail("applies to a rounded edge only");
    j.edge_radius = r->number_in(0.05, j.thickness);
  }
  if (auto a = e.find("angle_deg")) {
    if (j.edge != LapEdge::sheared) a->fail("applies to a sheared edge only");
    j.edge_angle = a->number_in(0, 45) * kDeg;
  }
  if (j.edge == LapEdge::rounded && !e.has("radius")) j.edge_radius = std::min(j.edge_radius, j.thickness);
}

JointSpec parse_joint(const Node& n) {
  n.expect_map().allow_only({"type",
                             "included_angle_deg",
                             "depth",
                             "root_gap",
                             "root_face",
                             "gap",
                             "thickness",
                             "height",
                             "width",
                             "mismatch",
                             "half_width",
                             "beads",
                             "gap_change_per_m",
                             "mismatch_change_per_m",
                             "bevel_angle_deg",
                             "square_side",
                             "root_radius",
                             "wall_angle_deg",
                             "seam_line",
                             "backing",
                             "web_side",
                             "rotation_deg",
                             "upper_side",
                             "edge"});
  JointSpec j;
  j.type = joint_type(n.at("type"));
  check_family_keys(n, j.type);
  const bool two_plates = j.type == JointType::fillet || j.type == JointType::outside_corner;
  j.included_angle = in(n, "included_angle_deg", two_plates ? 30 : 10,
                        j.type == JointType::outside_corner ? 175 : (two_plates ? 150 : 120), two_plates ? 90 : 60) *
                     kDeg;
  j.depth = in(n, "depth", 0.5, 60, j.depth);
  j.root_gap = in(n, "root_gap", 0, 10, j.root_gap);
  j.root_face = in(n, "root_face", 0, 20, j.root_face);
  j.gap = in(n, "gap", 0, 10, j.gap);
  j.thickness = in(n, "thickness", 0.3, 60, j.thickness);
  j.height = in(n, "height", 0.5, 100, j.height);
  j.width = in(n, "width", 1, 200, j.width);
  j.mismatch = in(n, "mismatch", -10, 10, j.mismatch);
  j.half_width = in(n, "half_width", 5, 500, j.half_width);
  j.gap_rate = in(n, "gap_change_per_m", -50, 50, 0) / 1000.0;
  j.mismatch_rate = in(n, "mismatch_change_per_m", -50, 50, 0) / 1000.0;
  j.bevel_angle = in(n, "bevel_angle_deg", 5, 70, j.bevel_angle / kDeg) * kDeg;
  if (auto v = n.find("square_side")) j.square_side = side(*v);
  j.root_radius = in(n, "root_radius", 0.5, 20, j.root_radius);
  j.wall_angle = in(n, "wall_angle_deg", 0, 45, j.wall_angle / kDeg) * kDeg;
  if (auto l = n.find("seam_line")) {
    l->expect_map().allow_only({"width", "albedo"});
    j.seam_line_width = in(*l, "width", 0, 5, j.seam_line_width);
    j.seam_line_albedo = in(*l, "albedo", 0, 1, j.seam_line_albedo);
  }
  if (auto b = n.find("backing")) j.backing = b->as<bool>();
  if (auto v = n.find("web_side")) j.web_side = side(*v);
  j.rotation = in(n, "rotation_deg", -45, 45, 0) * kDeg;
  if (auto v = n.find("upper_side")) j.upper_side = side(*v);
  if (auto e = n.find("edge")) parse_lap_edge(*e, j);
  if (j.root_face >= j.depth) n.at("root_face").fail("root face must be smaller than the groove depth");
  if (j.type == JointType::u_groove && j.depth - j.root_face < j.root_radius * (1 - std::sin(j.wall_angle)) - 1e-12)
    n.fail(
        "the rounded root does not fit under the plate top (need depth - root_face >= root_radius (1 - sin "
        "wall_angle))");
  if (auto b = n.find("beads")) {
    if (j.type != JointType::multi_pass) b->fail("beads apply to a multi_pass joint only");
    b->expect_map().allow_only({"count", "fill", "crown"});
    if (auto c = b->find("count")) {
      j.bead_count = c->as<int>();
      if (j.bead_count < 1 || j.bead_count > 6) c->fail("must be in [1, 6]");
    }
    j.bead_fill = in(*b, "fill", 0.2, 60, j.bead_fill);
    j.bead_crown = in(*b, "crown", 0.05, 10, j.bead_crown);
    if (j.bead_fill >= j.depth - j.root_face)
      b->at("fill").fail("beads must stay below the groove edges (fill < depth - root_face)");
  }
  const double wall = j.depth - j.root_face;
  double top = 2 * wall * std::tan(j.included_angle / 2) + j.root_gap;  // groove top width
  if (j.type == JointType::bevel) top = 2 * (wall * std::tan(j.bevel_angle) + j.root_gap / 2);
  if (j.type == JointType::u_groove)
    top = 2 * (j.root_gap / 2 + j.root_radius * std::cos(j.wall_angle) +
               (wall - j.root_radius * (1 - std::sin(j.wall_angle))) * std::tan(j.wall_angle));
  const bool groove = j.type == JointType::v_groove || j.type == JointType::multi_pass || j.type == JointType::bevel ||
                      j.type == JointType::u_groove;
  if (groove && top / 2 >= j.half_width) n.fail("the groove is wider than the plates (raise half_width)");
  if (j.type == JointType::step && j.width / 2 >= j.half_width) n.at("width").fail("the block is wider than the plate");
  return j;
}

PathSpec parse_path(const Node& n) {
  n.expect_map().allow_only({"start", "heading_deg", "segments", "rise_per_m", "twist_deg_per_m"});
  PathSpec p;
  if (auto s = n.find("start")) p.start = vec3(*s);
  p.heading = in(n, "heading_deg", -360, 360, 0) * kDeg;
  p.rise = in(n, "rise_per_m", -500, 500, 0) / 1000.0;
  p.twist_rate = in(n, "twist_deg_per_m", -90, 90, 0) * kDeg / 1000.0;
  if (auto segs = n.find("segments")) {
    segs->expect_sequence();
    if (segs->size() == 0 || segs->size() > 64) segs->fail("expected 1 to 64 segments");
    p.segments.clear();
    for (std::size_t i = 0; i < segs->size(); ++i) {
      const Node s = (*segs)[i];
      s.expect_map().allow_only({"line", "arc"});
      if (s.has("line") == s.has("arc")) s.fail("a segment is either {line: LENGTH} or {arc: {radius, angle_deg}}");
      if (auto l = s.find("line")) {
        p.segments.push_back({l->number_in(0.1, 1e5), 0.0});
      } else {
        const Node a = s.at("arc");
        a.expect_map().allow_only({"radius", "angle_deg"});
        const double r = a.at("radius").number_in(20, 1e5);
        const double ang = a.at("angle_deg").number_in(-360, 360) * kDeg;
        if (ang == 0) a.at("angle_deg").fail("an arc must turn (use a line)");
        p.segments.push_back({r * std::abs(ang), (ang > 0 ? 1 : -1) / r});
      }
    }
  }
  return p;
}

MotionSpec parse_motion(const Node& n) {
  n.expect_map().allow_only({"speed", "fps", "start", "offset", "offset_rpy_deg", "lateral_drift", "taught"});
  MotionSpec m;
  m.speed = in(n, "speed", 0, 1000, m.speed);
  m.fps = in(n, "fps", 0.1, 10000, m.fps);
  m.start = in(n, "start", -1e5, 1e5, m.start);
  if (auto o = n.find("offset")) m.offset = vec3(*o);
  if (m.offset.norm() > 50) n.at("offset").fail("the sensor offset from the seam must stay within 50 mm");
  if (auto o = n.find("offset_rpy_deg")) {
    m.offset_rpy = vec3(*o) * kDeg;
    if (m.offset_rpy.cwiseAbs().maxCoeff() > 30 * kDeg) o->fail("orientation offsets must stay within 30 deg");
  }
  m.lateral_rate = in(n, "lateral_drift", -100, 100, 0);
  if (auto t = n.find("taught")) {
    const std::string s = t->as<std::string>();
    if (s == "follow")
      m.taught = TaughtPath::follow;
    else if (s == "straight")
      m.taught = TaughtPath::straight;
    else
      t->fail("expected follow or straight");
  }
  return m;
}

// The realistic sensor: the figures measured on the real frames (docs/results/simulator-realism.md).
OpticsSpec realistic_optics() {
  OpticsSpec o;
  o.fwhm_px = 3.6;
  o.skew = 1.7;
  o.peak = 260;
  o.defocus_px_per_mm = 0.5;
  o.focus_offset = -4;
  o.speckle = 0.2;
  o.background = 0;
  o.read_noise = 1.5;
  o.black_level = 4;
  o.shot_noise = 0.25;
  o.ghost_ratio = 0.07;
  o.ghost_offset_px = -16.0;
  return o;
}

OpticsSpec parse_optics(const Node& n) {
  n.expect_map().allow_only({"preset", "fwhm_px", "skew", "peak", "defocus_px_per_mm", "focus_offset", "speckle",
                             "background", "gradient", "shot_noise", "read_noise", "black_level", "ghost",
                             "laser_origin", "blur_px", "gain"});
  OpticsSpec o;
  if (auto p = n.find("preset")) {
    const std::string s = p->as<std::string>();
    if (s == "realistic")
      o = realistic_optics();
    else if (s != "ideal")
      p->fail("expected ideal or realistic");
  }
  o.fwhm_px = in(n, "fwhm_px", 1.0, 60, o.fwhm_px);
  o.skew = in(n, "skew", 0.2, 5, o.skew);
  o.peak = in(n, "peak", 0, 5000, o.peak);
  o.defocus_px_per_mm = in(n, "defocus_px_per_mm", 0, 20, o.defocus_px_per_mm);
  o.focus_offset = in(n, "focus_offset", -500, 500, o.focus_offset);
  o.speckle = in(n, "speckle", 0, 2, o.speckle);
  o.blur_px = in(n, "blur_px", 0, 30, o.blur_px);
  o.gain = in(n, "gain", 0, 100, o.gain);
  o.background = in(n, "background", 0, 255, o.background);
  if (auto g = n.find("gradient")) {
    g->expect_sequence(2);
    o.gradient_u = (*g)[0].number_in(-1, 1);
    o.gradient_v = (*g)[1].number_in(-1, 1);
  }
  o.shot_noise = in(n, "shot_noise", 0, 10, o.shot_noise);
  o.read_noise = in(n, "read_noise", 0, 50, o.read_noise);
  o.black_level = in(n, "black_level", 0, 255, o.black_level);
  if (auto g = n.find("ghost")) {
    g->expect_map().allow_only({"ratio", "offset_px"});
    o.ghost_ratio = in(*g, "ratio", 0, 1, 0.06);
    o.ghost_offset_px = in(*g, "offset_px", -200, 200, 16.5);
  }
  if (auto l = n.find("laser_origin")) {
    o.laser_origin_c = vec3(*l);
    o.laser_origin_set = true;
  }
  return o;
}

Disturbances parse_disturbances(const Node& n, std::uint64_t seed, double path_length) {
  n.expect_map().allow_only({"arc", "spatter", "smoke", "reflection", "dirt", "scrap", "dropout"});
  Disturbances d;
  if (auto a = n.find("arc"); enabled(a)) {
    d.arc.enabled = true;
    if (!a->is_null()) {
      a->expect_map().allow_only(
          {"enabled", "behind", "lateral", "intensity", "radius", "halo_radius", "halo_intensity", "flicker"});
      d.arc.behind = in(*a, "behind", 0, 200, d.arc.behind);
      d.arc.lateral = in(*a, "lateral", -100, 100, d.arc.lateral);
      d.arc.intensity = in(*a, "intensity", 0, 1e5, d.arc.intensity);
      d.arc.radius = in(*a, "radius", 0.1, 50, d.arc.radius);
      d.arc.halo_radius = in(*a, "halo_radius", 0.1, 200, d.arc.halo_radius);
      d.arc.halo_intensity = in(*a, "halo_intensity", 0, 1e5, d.arc.halo_intensity);
      d.arc.flicker = in(*a, "flicker", 0, 1, d.arc.flicker);
    }
  }
  if (auto s = n.find("spatter"); enabled(s)) {
    d.spatter.enabled = true;
    if (!s->is_null()) {
      s->expect_map().allow_only({"enabled", "count", "length_px", "intensity"});
      if (auto c = s->find("count")) {
        d.spatter.count = c->as<int>();
        if (d.spatter.count < 0 || d.spatter.count > 500) c->fail("must be in [0, 500]");
      }
      d.spatter.length_px = in(*s, "length_px", 1, 300, d.spatter.length_px);
      d.spatter.intensity = in(*s, "intensity", 0, 1e4, d.spatter.intensity);
    }
  }
  if (auto s = n.find("smoke"); enabled(s)) {
    d.smoke.enabled = true;
    if (!s->is_null()) {
      s->expect_map().allow_only({"enabled", "density", "veil"});
      d.smoke.density = in(*s, "density", 0, 0.95, d.smoke.density);
      d.smoke.veil = in(*s, "veil", 0, 255, d.smoke.veil);
    }
  }
  if (auto r = n.find("reflection"); enabled(r)) {
    d.reflection.enabled = true;
    if (!r->is_null()) {
      r->expect_map().allow_only({"enabled", "ratio"});
      d.reflection.ratio = in(*r, "ratio", 0, 1, d.reflection.ratio);
    }
  }
  if (auto r = n.find("dirt"); enabled(r)) {
    auto& dirt = d.dirt;
    dirt.enabled = true;
    if (!r->is_null()) {
      r->expect_map().allow_only({"enabled", "patches_per_m", "length", "reflectance", "patches"});
      dirt.patches_per_m = in(*r, "patches_per_m", 0, 1000, dirt.patches_per_m);
      dirt.reflectance = in(*r, "reflectance", 0, 1, dirt.reflectance);
      if (auto l = r->find("length")) {
        l->expect_sequence(2);
        dirt.length_min = (*l)[0].number_in(0.1, 1000);
        dirt.length_max = (*l)[1].number_in(dirt.length_min, 1000);
      }
      if (auto ps = r->find("patches")) {
        ps->expect_sequence();
        for (std::size_t i = 0; i < ps->size(); ++i) {
          const Node p = (*ps)[i];
          p.expect_map().allow_only({"s", "y", "reflectance"});
          const Node s = p.at("s"), y = p.at("y");
          s.expect_sequence(2);
          y.expect_sequence(2);
          DirtPatch dp{s[0].as<double>(), s[1].as<double>(), y[0].as<double>(), y[1].as<double>(),
                       in(p, "reflectance", 0, 1, dirt.reflectance)};
          if (dp.s1 <= dp.s0) s.fail("expected [from, to] with from < to");
          if (dp.y1 <= dp.y0) y.fail("expected [from, to] with from < to");
          dirt.patches.push_back(dp);
        }
      }
    }
    // Random patches along the seam, fixed by the scene seed (dirt stays on the part).
    SplitMix rng(mix(seed, 0x64697274ull));
    const int n_random = int(std::lround(dirt.patches_per_m * path_length / 1000.0));
    if (n_random > 4096) r->fail("too many dirt patches for this path (at most 4096)");
    for (int i = 0; i < n_random; ++i) {
      const double s0 = rng.uniform() * path_length;
      const double len = dirt.length_min + rng.uniform() * (dirt.length_max - dirt.length_min);
      const double y0 = -15 + 30 * rng.uniform(), wy = 3 + 20 * rng.uniform();
      dirt.patches.push_back({s0, s0 + len, y0 - wy / 2, y0 + wy / 2, dirt.reflectance * rng.uniform()});
    }
  }
  if (auto s = n.find("dropout"); enabled(s)) {
    d.dropout.enabled = true;
    if (!s->is_null()) {
      s->expect_map().allow_only({"enabled", "count", "length_px", "residual"});
      if (auto c = s->find("count")) {
        d.dropout.count = c->as<int>();
        if (d.dropout.count < 0 || d.dropout.count > kMaxDropouts) c->fail("must be in [0, 8]");
      }
      d.dropout.length_px = in(*s, "length_px", 1, 1000, d.dropout.length_px);
      d.dropout.residual = in(*s, "residual", 0, 1, d.dropout.residual);
    }
  }
  if (auto s = n.find("scrap"); enabled(s)) {
    d.scrap.enabled = true;
    if (!s->is_null()) {
      s->expect_map().allow_only({"enabled", "at", "length", "width", "height", "lateral"});
      d.scrap.at = in(*s, "at", -1e5, 1e5, d.scrap.at);
      d.scrap.length = in(*s, "length", 0.1, 500, d.scrap.length);
      d.scrap.width = in(*s, "width", 0.1, 100, d.scrap.width);
      d.scrap.height = in(*s, "height", 0.1, 50, d.scrap.height);
      d.scrap.lateral = in(*s, "lateral", -100, 100, d.scrap.lateral);
    }
  }
  return d;
}

}  // namespace

std::string_view to_string(JointType t) noexcept {
  switch (t) {
    case JointType::v_groove: return "v_groove";
    case JointType::butt: return "butt";
    case JointType::lap: return "lap";
    case JointType::fillet: return "fillet";
    case JointType::multi_pass: return "multi_pass";
    case JointType::flat: return "flat";
    case JointType::step: return "step";
    case JointType::bevel: return "bevel";
    case JointType::u_groove: return "u_groove";
    case JointType::outside_corner: return "outside_corner";
  }
  return "unknown";
}

std::string_view to_string(Side s) noexcept { return s == Side::left ? "left" : "right"; }

std::string_view to_string(LapEdge e) noexcept {
  switch (e) {
    case LapEdge::square: return "square";
    case LapEdge::rounded: return "rounded";
    case LapEdge::sheared: return "sheared";
  }
  return "unknown";
}

std::string_view family(JointType t) noexcept {
  switch (t) {
    case JointType::v_groove:
    case JointType::u_groove: return "v-groove";
    case JointType::bevel: return "bevel";
    case JointType::butt: return "butt";
    case JointType::lap: return "lap";
    case JointType::fillet: return "fillet";
    case JointType::outside_corner: return "outside-corner";
    case JointType::multi_pass: return "multi-pass";
    case JointType::flat:
    case JointType::step: return "none";
  }
  return "unknown";
}

namespace {

Scene parse_root(const Node& root) {
  Scene s;
  s.source = root.file();
  root.expect_map().allow_only(
      {"name", "seed", "frames", "sensor", "joint", "path", "motion", "optics", "disturbances"});
  s.name = root.get<std::string>("name", "");
  if (auto n = root.find("seed")) {
    const long v = n->as<long>();
    if (v < 0) n->fail("expected a non-negative integer");
    s.seed = std::uint64_t(v);
  }
  if (auto n = root.find("frames")) {
    s.frames = n->as<int>();
    if (s.frames < 1 || s.frames > 1000000) n->fail("must be in [1, 1000000]");
  }
  if (auto n = root.find("sensor")) s.sensor = config::parse_sensor(*n, s.notes);
  s.joint = parse_joint(root.at("joint"));
  if (auto n = root.find("path")) s.path = parse_path(*n);
  if (auto n = root.find("motion")) s.motion = parse_motion(*n);
  if (auto n = root.find("optics")) s.optics = parse_optics(*n);
  double length = 0;
  for (const auto& seg : s.path.segments) length += seg.length;
  if (auto n = root.find("disturbances")) s.disturbances = parse_disturbances(*n, s.seed, length);
  if (s.disturbances.scrap.enabled && std::abs(s.disturbances.scrap.lateral) > s.joint.half_width)
    root.at("disturbances").at("scrap").at("lateral").fail("the scrap lies beside the plates");
  return s;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& name) { return parse_root(Node::parse_text(text, name)); }

Scene load_scene(const std::string& path) { return parse_root(Node::parse_file(path)); }

}  // namespace seamtrack::sim
