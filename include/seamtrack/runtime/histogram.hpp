// Fixed-size latency histogram: recorded by a real-time thread (relaxed atomic
// increments, no allocation), read by the status thread. Log-linear bins: 16
// per power of two, so quantiles are within about 4 % of the true value; the
// maximum is exact.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace seamtrack::runtime {

class LatencyHistogram {
public:
  static constexpr int kSubBins = 16;
  static constexpr int kOctaves = 40;  // 1 ns .. ~1100 s
  static constexpr int kBins = kOctaves * kSubBins;

  void record(std::int64_t ns) noexcept;
  void reset() noexcept;

  struct Summary {
    std::uint64_t count = 0;
    double p50_ns = 0, p90_ns = 0, p99_ns = 0, max_ns = 0, min_ns = 0, mean_ns = 0;
  };
  Summary summary() const noexcept;
  double quantile(double q) const noexcept;  // ns; 0 when empty
  std::uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }

  static int bin_of(std::int64_t ns) noexcept;
  static double bin_mid(int bin) noexcept;

private:
  std::array<std::atomic<std::uint32_t>, kBins> bins_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> max_{0};
  std::atomic<std::int64_t> min_{INT64_MAX};
  std::atomic<std::int64_t> sum_{0};
};

}  // namespace seamtrack::runtime
