// Recorded frames as a FrameSource, behaving like a camera: a directory of PNG
// frames in natural name order (frame2 before frame10), or a video file
// (replay.video, decoded by OpenCV videoio) in its frame order; paced at the configured
// rate through a timerfd (the pollable fd), handed out in at most `buffers`
// slots that must be requeued, sequence from 0, CLOCK_MONOTONIC timestamps at
// delivery. Every frame is decoded and reduced to 8-bit luma at start(), so the
// steady-state path allocates nothing and reads no file.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "seamtrack/capture/frame_source.hpp"
#include "seamtrack/config/capture_config.hpp"

namespace seamtrack::capture {

class ReplaySource final : public FrameSource {
public:
  explicit ReplaySource(const config::CaptureConfig& config);
  ~ReplaySource() override;

  void start() override;  // throws DeviceError (no frames, unreadable file or video, wrong size, too big)
  void stop() noexcept override;
  int fd() const noexcept override { return timer_fd_; }
  CaptureStatus wait(std::chrono::milliseconds timeout) noexcept override;
  CaptureStatus dequeue(FrameView& out) noexcept override;
  bool requeue(std::uint32_t index) noexcept override;
  const std::uint8_t* pixels(std::uint32_t index) const noexcept override;
  bool recover() noexcept override { return started_; }
  StreamFormat format() const noexcept override { return format_; }
  CaptureStats stats() const noexcept override { return stats_; }

  std::size_t frame_count() const noexcept { return names_.size(); }
  // File name of the frame a slot currently holds, "VIDEO#k" for a video's
  // frame k (for logs and tests).
  const std::string& frame_name(std::uint32_t index) const noexcept;

private:
  void decode_directory();
  void decode_video();
  void check_budget(std::size_t frames) const;  // throws past replay.max_bytes
  std::string source_name() const;
  bool exhausted() const noexcept;
  int free_slot() const noexcept;

  config::CaptureConfig config_;
  StreamFormat format_{};
  std::vector<std::string> names_;
  std::vector<std::uint8_t> pixels_;  // frame_count planes of width*height
  std::array<std::size_t, config::kMaxCaptureBuffers> slot_frame_{};
  std::array<bool, config::kMaxCaptureBuffers> slot_out_{};
  std::size_t next_frame_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint64_t permits_ = 0;  // timer ticks not yet turned into frames
  int timer_fd_ = -1;
  bool started_ = false;
};

// Natural order: digit runs compare as numbers ("f2" < "f10").
bool natural_less(const std::string& a, const std::string& b) noexcept;

}  // namespace seamtrack::capture
