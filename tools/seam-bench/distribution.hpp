// Latency samples → Google Benchmark counters: p50, p99, p99.9 and max, exact
// (sorted samples, not binned), in microseconds.
#pragma once

#include <time.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "suite.hpp"

namespace seamtrack::bench {

// This thread's CPU time: what a sample costs on one core when the machine is shared.
inline double thread_cpu_us() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// Sorts `us` in place. Nearest-rank quantiles; nothing reported when empty.
inline void report_distribution(benchmark::State& state, std::vector<double>& us, const std::string& prefix = "") {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  const auto q = [&](double f) {
    const auto rank = static_cast<std::size_t>(f * static_cast<double>(us.size()));
    return us[std::min(us.size() - 1, rank)];
  };
  state.counters[prefix + "p50_us"] = q(0.50);
  state.counters[prefix + "p99_us"] = q(0.99);
  state.counters[prefix + "p999_us"] = q(0.999);
  state.counters[prefix + "max_us"] = us.back();
  state.counters[prefix + "samples"] = static_cast<double>(us.size());
}

}  // namespace seamtrack::bench
