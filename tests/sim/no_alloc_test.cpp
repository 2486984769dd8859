// render() runs in the closed loop: it must not allocate after construction.
// The counting operator new/delete pair malloc/free; GCC (with sanitizers) sees the
// inlined pair across gtest's `new` and warns of a mismatch that is not there.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sim_test_util.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace seamtrack::sim;

TEST(Renderer, RenderDoesNotAllocate) {
  Renderer r = test::renderer(
      "joint: {type: multi_pass, beads: {count: 2}}\n"
      "optics: {preset: realistic}\n"
      "disturbances: {arc: {}, spatter: {}, smoke: {}, reflection: {}, dirt: {}, scrap: {at: 20}}\n");
  std::vector<std::uint8_t> px(std::size_t(r.width()) * std::size_t(r.height()));
  auto gt = r.make_ground_truth();
  const ImageView view{px.data(), r.width(), r.height(), r.width()};
  ASSERT_EQ(r.render_frame(0, view, gt), RenderStatus::ok);
  const long before = g_allocations.load();
  for (std::uint64_t k = 1; k < 6; ++k) ASSERT_EQ(r.render_frame(k, view, gt), RenderStatus::ok);
  EXPECT_EQ(g_allocations.load() - before, 0);
}
