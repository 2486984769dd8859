#include "seamtrack/sim/ground_truth_json.hpp"

#include <cmath>

#include "seamtrack/geometry/pose.hpp"

namespace seamtrack::sim {

namespace {
// Enough digits for 1e-6 px and 1e-6 mm, without 17-digit noise in the file.
double round6(double x) { return std::round(x * 1e6) / 1e6; }
nlohmann::json arr(const geometry::Vec3& v) { return {round6(v.x()), round6(v.y()), round6(v.z())}; }
}  // namespace

nlohmann::json to_json(const FeaturePoint& p) {
  if (!p.defined) return nullptr;
  return {{"pixel", {round6(p.pixel.x()), round6(p.pixel.y())}},
          {"camera_mm", arr(p.camera)},
          {"ee_mm", arr(p.end_effector)},
          {"world_mm", arr(p.world)},
          {"on_stripe", p.on_stripe},
          {"in_image", p.in_image}};
}

nlohmann::json to_json(const GroundTruth& gt, RenderStatus status, bool with_centre_line) {
  nlohmann::json j;
  j["frame"] = gt.frame;
  j["time_s"] = gt.time;
  j["status"] = status == RenderStatus::ok ? "ok" : std::string(to_string(status));
  j["seam_s_mm"] = round6(gt.seam_s);
  nlohmann::json m = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(round6(gt.w_T_e.matrix()(r, c)));
    m.push_back(row);
  }
  j["w_T_e"] = m;
  const geometry::Vec3 rpy = geometry::rpy_from_rotation(gt.w_T_e.linear()) * (180.0 / M_PI);
  const geometry::Vec3 t = gt.w_T_e.translation();
  j["w_xyz_rpy_deg"] = {round6(t.x()), round6(t.y()), round6(t.z()), round6(rpy.x()), round6(rpy.y()), round6(rpy.z())};
  nlohmann::json seam = to_json(gt.seam_point);
  if (!seam.is_null()) seam["feature"] = std::string(to_string(gt.seam_feature));
  j["seam_point"] = seam;
  nlohmann::json f = nlohmann::json::object();
  for (std::size_t k = 0; k < kFeatureCount; ++k) f[std::string(to_string(Feature(k)))] = to_json(gt.features[k]);
  j["features"] = f;
  j["joint"] = std::string(to_string(gt.joint));
  j["family"] = std::string(family(gt.joint));
  const auto num = [](double x) {
    return std::isfinite(x) ? nlohmann::json(round6(x) + 0.0) : nlohmann::json(nullptr);
  };
  j["gap_mm"] = num(gt.gap_mm);
  j["width_mm"] = num(gt.width_mm);
  j["mismatch_mm"] = num(gt.mismatch_mm);
  j["area_mm2"] = num(gt.area_mm2);
  j["joint_visible"] = gt.joint_visible;
  j["seam_glare"] = std::round(gt.seam_glare * 10) / 10;
  j["arc_on"] = gt.arc_on;
  j["scrap_in_view"] = gt.scrap_in_view;
  nlohmann::json drops = nlohmann::json::array();
  for (std::size_t k = 0; k < gt.n_dropouts; ++k)
    drops.push_back({std::round(gt.dropouts[k][0] * 100) / 100, std::round(gt.dropouts[k][1] * 100) / 100});
  j["dropouts"] = drops;
  if (with_centre_line) {
    nlohmann::json c = nlohmann::json::array();
    for (float v : gt.centre_v)
      c.push_back(std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(std::round(v * 1e4) / 1e4));
    j["centre_v"] = c;
  }
  return j;
}

nlohmann::json to_json(const JointSpec& j) {
  constexpr double kDegPerRad = 180.0 / M_PI;
  nlohmann::json o;
  o["type"] = std::string(to_string(j.type));
  const auto t = j.type;
  const bool groove =
      t == JointType::v_groove || t == JointType::u_groove || t == JointType::bevel || t == JointType::multi_pass;
  if (t == JointType::v_groove || t == JointType::multi_pass || t == JointType::fillet ||
      t == JointType::outside_corner)
    o["included_angle_deg"] = round6(j.included_angle * kDegPerRad);
  if (groove) {
    o["depth"] = round6(j.depth);
    o["root_face"] = round6(j.root_face);
  }
  if (groove || t == JointType::fillet) o["root_gap"] = round6(j.root_gap);
  if (groove || t == JointType::butt) o["mismatch"] = round6(j.mismatch);
  if (t == JointType::butt || t == JointType::lap || t == JointType::fillet) o["thickness"] = round6(j.thickness);
  switch (t) {
    case JointType::bevel:
      o["bevel_angle_deg"] = round6(j.bevel_angle * kDegPerRad);
      o["square_side"] = std::string(to_string(j.square_side));
      break;
    case JointType::u_groove:
      o["root_radius"] = round6(j.root_radius);
      o["wall_angle_deg"] = round6(j.wall_angle * kDegPerRad);
      break;
    case JointType::butt:
      o["gap"] = round6(j.gap);
      o["backing"] = j.backing;
      o["seam_line"] = {{"width", round6(j.seam_line_width)}, {"albedo", round6(j.seam_line_albedo)}};
      break;
    case JointType::fillet:
      o["web_side"] = std::string(to_string(j.web_side));
      o["rotation_deg"] = round6(j.rotation * kDegPerRad);
      break;
    case JointType::outside_corner: o["rotation_deg"] = round6(j.rotation * kDegPerRad); break;
    case JointType::lap: {
      o["upper_side"] = std::string(to_string(j.upper_side));
      nlohmann::json e = {{"type", std::string(to_string(j.edge))}};
      if (j.edge == LapEdge::rounded) e["radius"] = round6(j.edge_radius);
      if (j.edge == LapEdge::sheared) e["angle_deg"] = round6(j.edge_angle * kDegPerRad);
      o["edge"] = e;
      break;
    }
    case JointType::multi_pass:
      o["beads"] = {{"count", j.bead_count}, {"fill", round6(j.bead_fill)}, {"crown", round6(j.bead_crown)}};
      break;
    case JointType::step:
      o["height"] = round6(j.height);
      o["width"] = round6(j.width);
      break;
    case JointType::v_groove:
    case JointType::flat: break;
  }
  return o;
}

nlohmann::json to_json(const Scene& s) {
  constexpr double kDegPerRad = 180.0 / M_PI;
  nlohmann::json o;
  o["name"] = s.name;
  o["seed"] = s.seed;
  o["joint"] = to_json(s.joint);
  o["motion"] = {{"start", round6(s.motion.start)},
                 {"offset", arr(s.motion.offset)},
                 {"offset_rpy_deg", arr(s.motion.offset_rpy * kDegPerRad)}};
  const auto& p = s.optics;
  o["optics"] = {{"fwhm_px", round6(p.fwhm_px)},
                 {"skew", round6(p.skew)},
                 {"peak", round6(p.peak)},
                 {"speckle", round6(p.speckle)},
                 {"read_noise", round6(p.read_noise)},
                 {"shot_noise", round6(p.shot_noise)},
                 {"background", round6(p.background)},
                 {"black_level", round6(p.black_level)},
                 {"defocus_px_per_mm", round6(p.defocus_px_per_mm)},
                 {"blur_px", round6(p.blur_px)},
                 {"ghost", {{"ratio", round6(p.ghost_ratio)}, {"offset_px", round6(p.ghost_offset_px)}}}};
  const auto& d = s.disturbances;
  nlohmann::json w = nlohmann::json::object();
  if (d.arc.enabled)
    w["arc"] = {{"behind", round6(d.arc.behind)},           {"lateral", round6(d.arc.lateral)},
                {"intensity", round6(d.arc.intensity)},     {"radius", round6(d.arc.radius)},
                {"halo_radius", round6(d.arc.halo_radius)}, {"halo_intensity", round6(d.arc.halo_intensity)},
                {"flicker", round6(d.arc.flicker)}};
  if (d.spatter.enabled)
    w["spatter"] = {{"count", d.spatter.count},
                    {"length_px", round6(d.spatter.length_px)},
                    {"intensity", round6(d.spatter.intensity)}};
  if (d.smoke.enabled) w["smoke"] = {{"density", round6(d.smoke.density)}, {"veil", round6(d.smoke.veil)}};
  if (d.reflection.enabled) w["reflection"] = {{"ratio", round6(d.reflection.ratio)}};
  if (d.dropout.enabled)
    w["dropout"] = {{"count", d.dropout.count},
                    {"length_px", round6(d.dropout.length_px)},
                    {"residual", round6(d.dropout.residual)}};
  if (d.dirt.enabled) {
    nlohmann::json patches = nlohmann::json::array();
    for (const auto& q : d.dirt.patches)
      patches.push_back({{"s", {round6(q.s0), round6(q.s1)}},
                         {"y", {round6(q.y0), round6(q.y1)}},
                         {"reflectance", round6(q.reflectance)}});
    w["dirt"] = {{"patches", patches}};
  }
  if (d.scrap.enabled)
    w["scrap"] = {{"at", round6(d.scrap.at)},
                  {"length", round6(d.scrap.length)},
                  {"width", round6(d.scrap.width)},
                  {"height", round6(d.scrap.height)},
                  {"lateral", round6(d.scrap.lateral)}};
  o["disturbances"] = w;
  return o;
}

nlohmann::json to_json(const RandomDraw& d) {
  return {{"set_seed", d.set_seed},
          {"index", d.index},
          {"joint", std::string(to_string(d.joint))},
          {"family", d.family},
          {"fwhm_px", round6(d.fwhm_px)},
          {"skew", round6(d.skew)},
          {"tilt_deg", round6(d.tilt_deg)},
          {"roll_deg", round6(d.roll_deg)},
          {"standoff_mm", round6(d.standoff_mm)},
          {"lateral_mm", round6(d.lateral_mm)},
          {"arc_intensity", round6(d.arc_intensity)},
          {"disturbed", d.disturbed()},
          {"arc", d.arc},
          {"arc_beside", d.arc_beside},
          {"spatter", d.spatter},
          {"smoke", d.smoke},
          {"reflection", d.reflection},
          {"dropout", d.dropout},
          {"dirt", d.dirt},
          {"scrap", d.scrap}};
}

}  // namespace seamtrack::sim
