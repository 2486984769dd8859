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
  j["arc_on"] = gt.arc_on;
  j["scrap_in_view"] = gt.scrap_in_view;
  if (with_centre_line) {
    nlohmann::json c = nlohmann::json::array();
    for (float v : gt.centre_v)
      c.push_back(std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(std::round(v * 1e4) / 1e4));
    j["centre_v"] = c;
  }
  return j;
}

}  // namespace seamtrack::sim
