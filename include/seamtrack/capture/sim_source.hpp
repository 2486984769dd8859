// The stripe simulator as a FrameSource: every frame is rendered by
// sim::Renderer (noexcept, allocation-free) at delivery, from the robot's pose
// as last published in a PoseCell (closed loop: capture.sim.pose robot) or
// from the scene's own motion at t = sequence / fps (pose scene). Paced like
// every PacedSource. In closed loop no frame comes before the first pose (the
// capture thread sees a stall, as with a camera that is not streaming yet).
// Each slot keeps the frame's ground truth, readable while the slot is out.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "seamtrack/capture/paced_source.hpp"
#include "seamtrack/capture/pose_cell.hpp"
#include "seamtrack/sim/renderer.hpp"

namespace seamtrack::capture {

class SimSource final : public PacedSource {
public:
  // Loads the scene (throws ConfigError with the scene file's positions) and
  // checks its image size against the capture size (DeviceError).
  explicit SimSource(const config::CaptureConfig& config);
  ~SimSource() override;

  void start() override;  // allocates the slots; throws DeviceError

  // Closed loop: the cell the robot-I/O thread publishes to. Before start().
  void attach_pose(const PoseCell* cell) noexcept { pose_ = cell; }

  const sim::Renderer& renderer() const noexcept { return *renderer_; }
  // Truth of the frame a dequeued slot holds; nullptr if the slot is not out.
  const sim::GroundTruth* ground_truth(std::uint32_t index) const noexcept;
  sim::RenderStatus render_status(std::uint32_t index) const noexcept;
  std::uint64_t render_failures() const noexcept { return render_failures_; }

private:
  bool fill(std::uint32_t slot, std::uint32_t sequence) noexcept override;
  const std::uint8_t* slot_pixels(std::uint32_t slot) const noexcept override;

  std::unique_ptr<sim::Renderer> renderer_;
  const PoseCell* pose_ = nullptr;
  std::vector<std::uint8_t> planes_;  // `buffers` planes of width*height
  std::vector<sim::GroundTruth> truth_;
  std::array<sim::RenderStatus, config::kMaxCaptureBuffers> status_{};
  std::uint64_t render_failures_ = 0;
};

}  // namespace seamtrack::capture
