#include "seamtrack/runtime/recorder.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "seamtrack/common/error.hpp"
#include "seamtrack/geometry/pose.hpp"

namespace seamtrack::runtime {

namespace fs = std::filesystem;
using nlohmann::json;

Recorder::Recorder(const config::RecordConfig& config, int width, int height)
    : config_(config),
      width_(width),
      height_(height),
      free_(std::size_t(config.frame_slots)),
      filled_(std::size_t(config.frame_slots)) {
  std::error_code ec;
  fs::create_directories(fs::path(config_.dir) / "frames", ec);
  if (ec) throw Error("weld.record.dir " + config_.dir + ": " + ec.message());
  jsonl_.open(fs::path(config_.dir) / "records.jsonl", std::ios::trunc);
  if (!jsonl_) throw Error("weld.record.dir " + config_.dir + ": cannot write records.jsonl");
  if (config_.frame_decimation > 0) {
    planes_.assign(std::size_t(config_.frame_slots) * std::size_t(width) * std::size_t(height), 0);
    slot_sequence_.assign(std::size_t(config_.frame_slots), 0);
    for (int i = 0; i < config_.frame_slots; ++i) (void)free_.try_push(i);
  }
}

void Recorder::offer(std::uint32_t sequence, const std::uint8_t* data, int width, int height, int stride) noexcept {
  if (config_.frame_decimation <= 0 || sequence % std::uint32_t(config_.frame_decimation) != 0) return;
  if (!data || width != width_ || height != height_) return;
  offered_.fetch_add(1, std::memory_order_relaxed);
  int slot;
  if (!free_.try_pop(slot)) {
    dropped_.fetch_add(1, std::memory_order_relaxed);  // the writer is behind: never wait for it
    return;
  }
  std::uint8_t* dst = planes_.data() + std::size_t(slot) * std::size_t(width_) * std::size_t(height_);
  for (int r = 0; r < height; ++r) std::memcpy(dst + std::size_t(r) * std::size_t(width), data + std::size_t(r) * std::size_t(stride), std::size_t(width));
  slot_sequence_[std::size_t(slot)] = sequence;
  if (!filled_.try_push(slot)) dropped_.fetch_add(1, std::memory_order_relaxed);  // cannot happen: same capacity
}

void Recorder::write_pending() {
  int slot;
  while (filled_.try_pop(slot)) {
    const cv::Mat m(height_, width_, CV_8UC1, planes_.data() + std::size_t(slot) * std::size_t(width_) * std::size_t(height_));
    char name[64];
    std::snprintf(name, sizeof name, "frame_%08u.png", slot_sequence_[std::size_t(slot)]);
    if (cv::imwrite((fs::path(config_.dir) / "frames" / name).string(), m)) ++written_;
    (void)free_.try_push(slot);  // room for every slot
  }
}

namespace {
json vec(const auto& v) {
  json a = json::array();
  for (int i = 0; i < int(v.size()); ++i) a.push_back(v[i]);
  return a;
}
json pose(const geometry::Pose& p) {
  const geometry::Vec3 rpy = geometry::rpy_from_rotation(p.linear()) * (180 / M_PI);
  return json{vec(p.translation()), vec(rpy)};
}
}  // namespace

json Recorder::to_json(const FrameRecord& r) {
  json j = {{"seq", r.sequence}, {"frame_ns", r.frame_ns}, {"done_ns", r.done_ns}, {"state", to_string(r.state)},
            {"feature", r.feature}};
  if (r.feature) j["pixel"] = vec(r.pixel), j["point_e"] = vec(r.point_e);
  if (r.stepped)
    j["step"] = {{"status", r.step_status}, {"verdict", r.verdict}, {"error_px", vec(r.error_px)},
                 {"error_mm", vec(r.error_mm)}};
  if (r.commanded)
    j["command"] = {{"translation", vec(r.move.translation)}, {"rotation", vec(r.move.rotation)},
                    {"speed_mm_s", r.speed_mm_s}};
  j["robot"] = {{"have_pose", r.have_pose}, {"link", r.link}, {"pose_ns", r.pose_ns}};
  if (r.have_pose) j["robot"]["w_xyz_rpy_deg"] = pose(r.w_T_e);
  if (r.truth)
    j["truth"] = {{"w_xyz_rpy_deg", pose(r.true_w_T_e)}, {"seam_in_view", r.true_seam_in_view},
                  {"seam_w", vec(r.true_seam_w)}, {"seam_px", vec(r.true_seam_px)}, {"seam_s", r.true_seam_s}};
  return j;
}

void Recorder::add(const FrameRecord& r) {
  jsonl_ << to_json(r).dump() << '\n';
  ++records_;
}

void Recorder::finish(const std::vector<FrameRecord>&) {
  write_pending();
  jsonl_.flush();
}

json Recorder::summary() const {
  return {{"dir", config_.dir},
          {"records", records_},
          {"frame_decimation", config_.frame_decimation},
          {"frames_offered", offered_.load()},
          {"frames_written", written_},
          {"frames_dropped", dropped_.load()}};
}

}  // namespace seamtrack::runtime
