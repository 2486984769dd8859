#include "seamtrack/runtime/replay_recording.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "seamtrack/common/error.hpp"
#include "seamtrack/control/hybrid_servo.hpp"
#include "seamtrack/control/safety.hpp"
#include "seamtrack/geometry/pose.hpp"
#include "seamtrack/vision/pipeline.hpp"

namespace seamtrack::runtime {

namespace fs = std::filesystem;
using geometry::Vec3;
using nlohmann::json;

namespace {
Vec3 vec3(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }
geometry::Pose pose(const json& j) { return geometry::pose_from_xyz_rpy(vec3(j[0]), vec3(j[1]) * (M_PI / 180)); }
}  // namespace

json replay_recording(const config::Config& cfg, const std::string& dir, const std::string& out_jsonl) {
  std::ifstream in(fs::path(dir) / "records.jsonl");
  if (!in) throw Error("replay " + dir + ": no records.jsonl");
  vision::Pipeline pipeline(cfg.vision, cfg.sensor);
  vision::FrameResult result = pipeline.make_result();
  control::ServoSettings settings = cfg.control.servo;
  settings.period_s = 1.0 / (cfg.capture.fps > 0 ? cfg.capture.fps : 25.0);
  control::HybridServo servo(cfg.sensor.model(), settings);
  control::SafetyGate gate(cfg.control.limits);
  std::ofstream out;
  if (!out_jsonl.empty()) out.open(out_jsonl, std::ios::trunc);

  geometry::Vec2 teach_sum = geometry::Vec2::Zero();
  int teach_n = 0;
  bool tracking = false, have_last = false;
  geometry::Pose last = geometry::Pose::Identity();
  std::uint64_t records = 0, reprocessed = 0, stepped = 0, compared = 0;
  double max_px = 0, max_cmd = 0;
  std::string line;
  while (std::getline(in, line)) {
    const json r = json::parse(line);
    ++records;
    const std::string state = r["state"];
    // Vision again on the frames that were kept.
    char name[64];
    std::snprintf(name, sizeof name, "frame_%08u.png", r["seq"].get<unsigned>());
    const fs::path png = fs::path(dir) / "frames" / name;
    bool feature = r["feature"].get<bool>();
    geometry::Vec2 px = feature ? geometry::Vec2(r["pixel"][0], r["pixel"][1]) : geometry::Vec2::Zero();
    Vec3 pe = feature ? vec3(r["point_e"]) : Vec3::Zero();
    json o = {{"seq", r["seq"]}, {"state", state}};
    if (fs::exists(png)) {
      const cv::Mat img = cv::imread(png.string(), cv::IMREAD_GRAYSCALE);
      if (!img.empty()) {
        pipeline.process(img, result);
        ++reprocessed;
        const bool ok = result.ok();
        if (ok && feature) max_px = std::max(max_px, (result.seam.uv - px).norm());
        o["feature"] = ok;
        feature = ok;
        if (ok) {
          px = result.seam.uv;
          pe = cfg.sensor.hand_eye * result.seam.xyz;
          o["pixel"] = {px.x(), px.y()};
        }
      }
    }
    if (state == "teach" && feature && teach_n < cfg.control.teach_frames) {
      teach_sum += px;
      if (++teach_n == cfg.control.teach_frames) servo.teach(teach_sum / teach_n);
    }
    if (state != "tracking") {
      tracking = false;
    } else {
      if (!tracking) {
        servo.reset();
        gate.reset();
        have_last = false;
        tracking = true;
      }
      const json& rob = r["robot"];
      const geometry::Pose w_T_e = rob["have_pose"].get<bool>() ? pose(rob["w_xyz_rpy_deg"]) : geometry::Pose::Identity();
      geometry::Pose executed = geometry::Pose::Identity();
      if (rob["have_pose"].get<bool>()) {
        if (have_last) executed = last.inverse() * w_T_e;
        last = w_T_e;
        have_last = true;
      }
      control::Feature f;
      f.valid = feature;
      f.pixel = px;
      f.point_ee = pe;
      control::StepResult step = servo.step(f, executed, w_T_e);
      const Vec3 torch = w_T_e * settings.torch_tcp;
      const control::SafetyVerdict v = gate.check(step.move, step.correction, settings.period_s, torch, w_T_e.linear());
      ++stepped;
      o["verdict"] = control::to_string(v);
      o["command"] = {step.move.translation.x(), step.move.translation.y(), step.move.translation.z()};
      if (r.contains("command")) {
        const double d = (step.move.translation - vec3(r["command"]["translation"])).norm();
        o["recorded_command"] = r["command"]["translation"];
        o["command_diff_mm"] = d;
        max_cmd = std::max(max_cmd, d);
        ++compared;
      }
    }
    if (out) out << o.dump() << '\n';
  }
  return {{"records", records},      {"frames_reprocessed", reprocessed}, {"taught", servo.taught()},
          {"steps", stepped},        {"commands_compared", compared},     {"max_pixel_diff_px", max_px},
          {"max_command_diff_mm", max_cmd}};
}

}  // namespace seamtrack::runtime
