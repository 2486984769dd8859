#include <gtest/gtest.h>

#include <thread>

#include "seamtrack/common/spsc_queue.hpp"

using seamtrack::SpscQueue;

TEST(SpscQueue, FullAndEmpty) {
  SpscQueue<int> q(3);
  int v = 0;
  EXPECT_FALSE(q.try_pop(v));
  EXPECT_TRUE(q.try_push(1));
  EXPECT_TRUE(q.try_push(2));
  EXPECT_TRUE(q.try_push(3));
  EXPECT_FALSE(q.try_push(4));
  EXPECT_EQ(q.size(), 3u);
  ASSERT_TRUE(q.try_pop(v));
  EXPECT_EQ(v, 1);
  EXPECT_TRUE(q.try_push(4));
  const auto skipped = q.pop_latest(v);
  ASSERT_TRUE(skipped);
  EXPECT_EQ(*skipped, 2u);
  EXPECT_EQ(v, 4);
  EXPECT_TRUE(q.empty());
}

TEST(SpscQueue, TwoThreadsKeepOrderAndLoseNothing) {
  constexpr std::uint64_t kCount = 200000;
  SpscQueue<std::uint64_t> q(64);
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kCount;)
      if (q.try_push(i)) ++i;
  });
  std::uint64_t expect = 1, v = 0;
  while (expect <= kCount)
    if (q.try_pop(v)) {
      ASSERT_EQ(v, expect);
      ++expect;
    }
  producer.join();
  EXPECT_TRUE(q.empty());
}
