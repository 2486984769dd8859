// Counts global operator new calls while armed (the test binary replaces it).
#pragma once

#include <atomic>
#include <cstddef>

namespace seamtrack::test {
extern std::atomic<bool> g_count_allocations;
extern std::atomic<std::size_t> g_allocations;

struct AllocationScope {
  AllocationScope() { g_allocations = 0, g_count_allocations = true; }
  ~AllocationScope() { g_count_allocations = false; }
  std::size_t count() const { return g_allocations.load(); }
};
}  // namespace seamtrack::test
