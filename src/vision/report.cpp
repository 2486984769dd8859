#include "seamtrack/vision/report.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace seamtrack::vision {

namespace {
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
double round_to(double v, double q) { return std::round(v / q) * q; }
}  // namespace

std::string to_json_line(const std::string& image, const FrameResult& r) {
  nlohmann::json j;
  j["image"] = image;
  j["ok"] = r.ok();
  j["error"] = r.ok() ? std::string() : std::string(to_string(r.status)) + ": " + r.reason;
  j["method"] = std::string(to_string(r.method));
  j["joint"] = std::string(to_string(r.joint));
  auto feats = nlohmann::json::array();
  if (r.ok()) {
    for (std::size_t i = 0; i < r.feature_count; ++i) {
      const Feature& f = r.features[i];
      feats.push_back({{"name", std::string(to_string(f.name))},
                       {"u", round_to(f.uv.x(), 1e-3)},
                       {"v", round_to(f.uv.y(), 1e-3)},
                       {"x", round_to(f.xyz.x(), 1e-4)},
                       {"y", round_to(f.xyz.y(), 1e-4)},
                       {"z", round_to(f.xyz.z(), 1e-4)},
                       {"confidence", round_to(f.confidence, 1e-3)}});
    }
    j["seam"] = {{"u", round_to(r.seam.uv.x(), 1e-3)},  {"v", round_to(r.seam.uv.y(), 1e-3)},
                 {"x", round_to(r.seam.xyz.x(), 1e-4)}, {"y", round_to(r.seam.xyz.y(), 1e-4)},
                 {"z", round_to(r.seam.xyz.z(), 1e-4)}, {"confidence", round_to(r.seam.confidence, 1e-3)}};
  } else {
    j["seam"] = nullptr;
  }
  j["features"] = feats;
  j["gap_mm"] = r.ok() ? number_or_null(round_to(r.gap_mm, 1e-4)) : nullptr;
  j["width_mm"] = r.ok() ? number_or_null(round_to(r.width_mm, 1e-4)) : nullptr;
  j["mismatch_mm"] = r.ok() ? number_or_null(round_to(r.mismatch_mm, 1e-4)) : nullptr;
  j["area_mm2"] = r.ok() ? number_or_null(round_to(r.area_mm2, 1e-4)) : nullptr;
  j["time_us"] = round_to(r.time_us, 0.1);
  return j.dump();
}

std::string error_json_line(const std::string& image, const std::string& error) {
  nlohmann::json j;
  j["image"] = image;
  j["ok"] = false;
  j["error"] = error;
  j["method"] = nullptr;
  j["features"] = nlohmann::json::array();
  j["seam"] = nullptr;
  j["gap_mm"] = nullptr;
  j["width_mm"] = nullptr;
  j["mismatch_mm"] = nullptr;
  j["area_mm2"] = nullptr;
  j["time_us"] = nullptr;
  return j.dump();
}

}  // namespace seamtrack::vision
