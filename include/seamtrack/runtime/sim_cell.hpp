// A simulated welding cell in one process, for seam-bench and the daemon-wide
// tests: seamd's Daemon on rendered stripe frames (replayed at a set rate), the
// UP6 controller emulator on loopback UDP, everything in a temporary directory.
// Start-up only: the constructor renders, writes and starts (throws on failure).
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "seamtrack/runtime/daemon.hpp"

namespace seamtrack::robot::sim {
class Simulator;
}

namespace seamtrack::runtime {

struct SimCellOptions {
  double fps = 200;                                  // capture.fps
  std::string scene_yaml = "joint: {type: v_groove}\n";  // sim::parse_scene text
  int frames = 50;                                   // rendered once, replayed in a loop
  std::string extra_yaml;                            // more daemon config (top-level keys not set here)
};

class SimCell {
public:
  explicit SimCell(SimCellOptions options);
  ~SimCell();
  SimCell(const SimCell&) = delete;
  SimCell& operator=(const SimCell&) = delete;

  // teach, wait until taught, start, wait until tracking. False (error() says
  // why) when a step does not happen within `timeout`.
  bool track(std::chrono::milliseconds timeout = std::chrono::seconds(20));
  nlohmann::json request(const std::string& cmd);  // as the status socket would
  nlohmann::json stats() { return request("stats"); }
  nlohmann::json status() { return request("status"); }
  Daemon& daemon() noexcept { return *daemon_; }
  const std::string& error() const noexcept { return error_; }
  // "replay 768x576 at 200 fps, robot udp 127.0.0.1:P, threads fifo/fifo/fifo"
  std::string describe() const;

private:
  bool wait_for(const char* what, std::chrono::milliseconds timeout, bool (*done)(const nlohmann::json&));

  SimCellOptions options_;
  std::string dir_;
  std::unique_ptr<robot::sim::Simulator> robot_;
  std::unique_ptr<Daemon> daemon_;
  std::string error_;
  int width_ = 0, height_ = 0, port_ = 0;
};

}  // namespace seamtrack::runtime
