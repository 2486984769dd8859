// The `capture:` section: which frame source, and how to negotiate it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "seamtrack/config/node.hpp"

namespace seamtrack::config {

// Pixel formats a camera may deliver; the capture stage reduces each to 8-bit luma.
enum class PixelFormat : std::uint8_t {
  grey,  // V4L2_PIX_FMT_GREY: 8-bit luma, used in place (no copy)
  y10,   // V4L2_PIX_FMT_Y10: 10 bits in 16-bit little-endian words
  y16,   // V4L2_PIX_FMT_Y16: 16-bit little-endian
  yuyv,  // V4L2_PIX_FMT_YUYV: Y0 U Y1 V, luma kept
};
// "GREY", "Y10", "Y16", "YUYV" (config spelling).
std::string_view to_string(PixelFormat f) noexcept;
std::optional<PixelFormat> parse_pixel_format(std::string_view name) noexcept;

enum class SourceKind : std::uint8_t { v4l2, replay, sim };
std::string_view to_string(SourceKind k) noexcept;

struct ReplayConfig {
  std::string dir;                     // PNG frames, played in natural name order
  std::string video;                   // or a video file (OpenCV videoio), in its frame order
  bool loop = false;                   // start again at the end instead of end_of_stream
  std::uint64_t max_bytes = 1ull << 30;  // all frames are decoded at start; refuse more than this
};

// Where the simulator source takes the pose it renders from.
enum class SimPose : std::uint8_t {
  robot,  // the robot's pose as the robot-I/O thread last read it (closed loop)
  scene,  // the scene's own motion (open loop, like seam-render)
};

struct SimCaptureConfig {
  std::string scene;                 // scene YAML (docs/simulator.md), resolved against the config's directory
  SimPose pose = SimPose::robot;
};

struct CaptureConfig {
  SourceKind source = SourceKind::v4l2;
  std::string device = "/dev/video0";
  int input = -1;                  // VIDIOC_S_INPUT index; -1 leaves the device's choice
  int width = 0;                   // 0: the sensor's image size
  int height = 0;
  double fps = 60;                 // requested rate; replay paces to it (0: as fast as consumed)
  PixelFormat pixel_format = PixelFormat::grey;
  int buffers = 4;                 // mmap buffers, 4..32
  std::optional<int> exposure_us;  // manual exposure when set (V4L2_CID_EXPOSURE_ABSOLUTE)
  std::optional<int> gain;         // manual gain when set (V4L2_CID_GAIN)
  int timeout_ms = 200;            // no frame for this long: camera stalled
  int reopen_interval_ms = 500;    // between recovery attempts after the device went away
  ReplayConfig replay{};
  SimCaptureConfig sim{};
};

inline constexpr int kMinCaptureBuffers = 4;
inline constexpr int kMaxCaptureBuffers = 32;

// Defaults at the sensor's image size (no `capture:` section).
CaptureConfig default_capture(int sensor_width, int sensor_height);

// Parses a `capture:` map. width/height default to (and must equal) the sensor's
// image size, because the calibration is only valid at that size.
CaptureConfig parse_capture(const Node& node, int sensor_width, int sensor_height);

}  // namespace seamtrack::config
