#pragma once
// Measures how long the guest stood still while a timing check ran. A loaded host
// deschedules the whole TCG guest now and then (seconds, once 5 s in CI): every
// clock jumps, and a deadline check would blame the code for the host's pause.
// Upper bounds add worst_ms(); a hang of the code itself still fails them, since
// the meter keeps ticking while the code under test does not.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

namespace vmtest {

class StallMeter {
public:
  StallMeter() : thread_([this] { run(); }) {}
  ~StallMeter() {
    stop_ = true;
    thread_.join();
  }
  StallMeter(const StallMeter&) = delete;
  StallMeter& operator=(const StallMeter&) = delete;

  // The longest oversleep of a 5 ms nap so far, in ms.
  double worst_ms() const { return double(worst_us_.load()) / 1000.0; }

private:
  void run() {
    using Clock = std::chrono::steady_clock;
    constexpr auto nap = std::chrono::milliseconds(5);
    while (!stop_) {
      const auto t0 = Clock::now();
      std::this_thread::sleep_for(nap);
      const auto over = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0 - nap).count();
      worst_us_ = std::max<long long>(worst_us_.load(), over);
    }
  }

  std::atomic<bool> stop_{false};
  std::atomic<long long> worst_us_{0};
  std::thread thread_;
};

}  // namespace vmtest
