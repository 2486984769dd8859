// Counts calls of the global operator new while a scope is open. Linking
// seamtrack_alloc_counter into a test binary replaces every form of
// operator new/delete (plain, array, nothrow, aligned) with one malloc/free
// pair, so sanitizers see matching allocation and release.
#pragma once

#include <cstddef>

namespace seamtrack::test {

class AllocationScope {
public:
  // all: every thread; this_one: the thread that opened the scope; tagged: the
  // threads that called tag_this_thread() (e.g. a daemon's real-time threads).
  enum class Threads { all, this_one, tagged };
  static void tag_this_thread() noexcept;
  explicit AllocationScope(Threads which = Threads::all) noexcept;
  ~AllocationScope();
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;

  // Allocations counted since the scope opened.
  std::size_t count() const noexcept;

private:
  Threads which_;
};

}  // namespace seamtrack::test
