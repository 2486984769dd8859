#include "seamtrack/weldsim/replay_recording.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "seamtrack/common/error.hpp"
#include "seamtrack/runtime/frame_step.hpp"
#include "seamtrack/runtime/live_keys.hpp"
#include "seamtrack/vision/pipeline.hpp"
#include "seamtrack/weldsim/recorder.hpp"

namespace seamtrack::weldsim {

namespace fs = std::filesystem;
using nlohmann::json;
using runtime::FrameDecision;
using runtime::FrameInput;
using runtime::FrameOutcome;
using runtime::FrameRecord;
using runtime::FrameStep;
using runtime::LiveSettings;
using runtime::StepEvents;

namespace {
bool is_hold(FrameDecision d) { return d == FrameDecision::hold_feature_lost || d == FrameDecision::hold_limit; }
}  // namespace

json replay_recording(const config::Config& cfg, const std::string& dir, const std::string& out_jsonl) {
  const fs::path records_path = fs::path(dir) / "records.jsonl";
  std::ifstream in(records_path);
  if (!in) throw Error("replay " + dir + ": no records.jsonl");
  vision::Pipeline pipeline(cfg.vision, cfg.sensor);
  vision::FrameResult result = pipeline.make_result();
  FrameStep step(cfg);  // the servo thread's own per-frame decision
  std::ofstream out;
  if (!out_jsonl.empty()) out.open(out_jsonl, std::ios::trunc);

  StepEvents applied;  // the recorded operator events replayed so far
  // The live settings as last recorded: the first set is the daemon's start-up
  // one (the replay keeps CONFIG's), later ones carry the operator's changes,
  // which are applied key by key on top of CONFIG's settings.
  json recorded_live = nullptr;
  LiveSettings live = step.live();
  std::uint64_t live_changes = 0;
  std::uint64_t records = 0, reprocessed = 0, stepped = 0, commands = 0, compared = 0, decided = 0, differ = 0;
  std::uint64_t holds_recorded = 0, holds_replayed = 0;
  json first_difference = nullptr;
  double max_px = 0, max_cmd = 0, max_rot = 0;
  std::string line;
  for (std::size_t lineno = 1; std::getline(in, line); ++lineno) {
    json j;
    FrameRecord rec;
    try {
      j = json::parse(line);
      rec = Recorder::from_json(j);
    } catch (const std::exception& e) {
      throw Error(records_path.string() + ":" + std::to_string(lineno) + ": " + e.what());
    }
    ++records;
    // Vision again on the frames that were kept.
    FrameInput fin = FrameStep::input_of(rec);
    char name[64];
    std::snprintf(name, sizeof name, "frame_%08u.png", rec.sequence);
    const fs::path png = fs::path(dir) / "frames" / name;
    if (fs::exists(png)) {
      const cv::Mat img = cv::imread(png.string(), cv::IMREAD_GRAYSCALE);
      if (!img.empty()) {
        pipeline.process(img, result);
        ++reprocessed;
        fin.feature = result.ok();
        fin.pixel = fin.feature ? result.seam.uv : geometry::Vec2::Zero();
        fin.joint = fin.feature ? result.joint : vision::JointType::none;
        fin.point_e = fin.feature ? geometry::Vec3(cfg.sensor.hand_eye * result.seam.xyz) : geometry::Vec3::Zero();
        if (fin.feature && rec.feature) max_px = std::max(max_px, (fin.pixel - rec.pixel).norm());
      }
    }
    // The operator's live changes, teach / start / resume where the daemon applied them.
    if (const auto l = j.find("live"); l != j.end()) {
      if (!l->is_object()) throw Error(records_path.string() + ":" + std::to_string(lineno) + ": live: not an object");
      if (!recorded_live.is_null()) {
        bool changed = false;
        for (const auto& [key, value] : l->items()) {
          if (recorded_live.contains(key) && recorded_live[key] == value) continue;
          try {
            live = runtime::with_live_value(live, key, value.dump(), "live");
          } catch (const std::exception& e) {
            throw Error(records_path.string() + ":" + std::to_string(lineno) + ": live: " + key + ": " + e.what());
          }
          changed = true;
          ++live_changes;
        }
        if (changed) step.set_live(live);
      }
      recorded_live = *l;
    }
    if (rec.events.teach != applied.teach) step.begin_teach(), pipeline.fix_joint(vision::JointType::none);
    if (rec.events.track != applied.track) step.begin_tracking(rec.events.reset != applied.reset);
    applied = rec.events;

    const FrameOutcome o = step.decide(fin);
    if (o.decision == FrameDecision::taught) pipeline.fix_joint(step.taught_joint());  // as the daemon does
    FrameRecord rep = rec;  // the recorded frame and robot state; feature and decision replayed
    step.record(fin, o, rep);
    stepped += o.stepped;
    commands += rep.commanded;
    holds_replayed += is_hold(rep.decision);

    json oj = Recorder::to_json(rep);
    if (j.contains("decision")) {
      ++decided;
      holds_recorded += is_hold(rec.decision);
      if (rec.decision != rep.decision) {
        ++differ;
        if (first_difference.is_null())
          first_difference = {
              {"seq", rec.sequence}, {"recorded", to_string(rec.decision)}, {"replayed", to_string(rep.decision)}};
      }
      oj["recorded_decision"] = to_string(rec.decision);
    }
    if (rec.commanded && rep.commanded) {
      const double d = (rep.move.translation - rec.move.translation).norm();
      const double r = (rep.move.rotation - rec.move.rotation).norm() * (180 / M_PI);
      oj["recorded_command"] = j["command"];
      oj["command_diff_mm"] = d;
      max_cmd = std::max(max_cmd, d);
      max_rot = std::max(max_rot, r);
      ++compared;
    }
    if (out) out << oj.dump() << '\n';
  }
  return {{"records", records},
          {"frames_reprocessed", reprocessed},
          {"taught", step.servo().taught()},
          {"steps", stepped},
          {"commands", commands},
          {"decisions_compared", decided},
          {"decisions_differ", differ},
          {"first_difference", first_difference},
          {"holds", {{"recorded", holds_recorded}, {"replayed", holds_replayed}}},
          {"commands_compared", compared},
          {"live_changes_applied", live_changes},
          {"max_pixel_diff_px", max_px},
          {"max_command_diff_mm", max_cmd},
          {"max_rotation_diff_deg", max_rot}};
}

}  // namespace seamtrack::weldsim
