#include <gtest/gtest.h>

#include <spdlog/sinks/ostream_sink.h>

#include <sstream>

#include "seamtrack/log/rt_log.hpp"

using namespace seamtrack::log;

TEST(RtLog, FormatsScalarArguments) {
  init({Level::debug, Sink::plain, "test"});
  RtLogger l("servo", 8);
  ASSERT_TRUE(l.info("frame {} late by {:.1f} us ({}, {})", 42u, 12.25, true, "cap"));
  RtRecord r;
  ASSERT_TRUE(l.pop(r));
  EXPECT_EQ(format_record(r), "frame 42 late by 12.2 us (true, cap)");
}

TEST(RtLog, FullRingDropsAndCounts) {
  init({Level::info, Sink::plain, "test"});
  RtLogger l("servo", 2);
  EXPECT_TRUE(l.warn("a"));
  EXPECT_TRUE(l.warn("b"));
  EXPECT_FALSE(l.warn("c"));
  EXPECT_EQ(l.dropped(), 1u);
}

TEST(RtLog, BelowLevelIsFiltered) {
  init({Level::warn, Sink::plain, "test"});
  RtLogger l("servo", 2);
  EXPECT_TRUE(l.info("ignored"));
  RtRecord r;
  EXPECT_FALSE(l.pop(r));
}

TEST(RtLog, DrainWritesToTheCategoryLogger) {
  init({Level::info, Sink::plain, "test"});
  std::ostringstream out;
  auto logger = get("rio");
  logger->sinks().push_back(std::make_shared<spdlog::sinks::ostream_sink_mt>(out));
  RtLogger l("rio", 4);
  LogDrain drain;
  drain.add(l);
  ASSERT_TRUE(l.error("link down after {} retries", 3));
  EXPECT_EQ(drain.drain_once(), 1u);
  EXPECT_NE(out.str().find("link down after 3 retries"), std::string::npos);
  logger->sinks().pop_back();
}

TEST(RtLog, BadFormatIsReportedNotThrown) {
  RtLogger l("servo", 2);
  init({Level::info, Sink::plain, "test"});
  RtLogger l2("servo", 2);
  ASSERT_TRUE(l2.info("{} {}", 1));
  RtRecord r;
  ASSERT_TRUE(l2.pop(r));
  EXPECT_NE(format_record(r).find("bad real-time log format"), std::string::npos);
}
