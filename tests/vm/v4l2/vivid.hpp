// Test-side control of the vivid virtual camera in the guest: loopback set-up
// (HDMI input/output, DV timings, loop_video), its fault-injection controls, and
// an output streamer that writes deterministic frames for the capture side to see.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace vmtest {

inline constexpr const char* kCaptureNode = "/dev/video0";
inline constexpr const char* kOutputNode = "/dev/video1";

// A vivid control id found by its name ("Loop Video", "Disconnect", ...); throws if absent.
std::uint32_t find_control(int fd, const std::string& name);
void set_control(const char* node, const std::string& name, int value);
int get_control(const char* node, std::uint32_t id);
// The capture rate the node reports (VIDIOC_G_PARM), frames per second; 0 if none.
double frame_rate(const char* node);

// Selects HDMI on the capture node and its first DV timing (640x480p59), turns
// loop_video on and the OSD off. Returns the capture input index to configure.
int prepare_capture_loopback();

// Streams frames to the output node from a thread, cycling through `frames`
// (each exactly width*height*bpp bytes), until stopped.
class OutputStreamer {
public:
  OutputStreamer(std::uint32_t fourcc, int width, int height, int bytes_per_pixel,
                 std::vector<std::vector<std::uint8_t>> frames);
  ~OutputStreamer();
  void start();  // configures HDMI output, format, buffers; STREAMON; thread
  void stop();
  std::uint64_t written() const { return written_.load(); }

private:
  void run();
  std::uint32_t fourcc_;
  int width_, height_, bpp_;
  std::vector<std::vector<std::uint8_t>> frames_;
  int fd_ = -1;
  std::vector<std::pair<void*, std::size_t>> maps_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> written_{0};
  std::thread thread_;
};

}  // namespace vmtest
