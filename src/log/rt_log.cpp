#include "seamtrack/log/rt_log.hpp"

#include <fmt/args.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

namespace seamtrack::log {

RtLogger::RtLogger(const char* category, std::size_t capacity)
    : category_(category), min_level_(log::level()), ring_(capacity) {}

std::string format_record(const RtRecord& rec) {
  fmt::dynamic_format_arg_store<fmt::format_context> store;
  for (std::size_t i = 0; i < rec.argc && i < 4; ++i) {
    const RtArg& a = rec.args[i];
    switch (a.kind) {
      case RtArg::Kind::i64: store.push_back(a.i); break;
      case RtArg::Kind::u64: store.push_back(a.u); break;
      case RtArg::Kind::f64: store.push_back(a.f); break;
      case RtArg::Kind::boolean: store.push_back(a.b); break;
      case RtArg::Kind::static_str: store.push_back(a.s ? a.s : "(null)"); break;
      case RtArg::Kind::none: store.push_back("?"); break;
    }
  }
  try {
    return fmt::vformat(rec.format, store);
  } catch (const fmt::format_error& e) {
    return std::string("bad real-time log format '") + rec.format + "': " + e.what();
  }
}

LogDrain::LogDrain(std::chrono::milliseconds period) : period_(period) {}

LogDrain::~LogDrain() { stop(); }

void LogDrain::add(RtLogger& logger) { sources_.push_back({&logger, 0}); }

std::size_t LogDrain::drain_once() {
  std::size_t n = 0;
  RtRecord rec;
  for (Source& src : sources_) {
    auto logger = log::get(src.logger->category());
    while (src.logger->pop(rec)) {
      const auto lvl = static_cast<spdlog::level::level_enum>(static_cast<int>(rec.level));
      const auto tp = spdlog::log_clock::time_point(
          std::chrono::duration_cast<spdlog::log_clock::duration>(std::chrono::nanoseconds(rec.wall_ns)));
      logger->log(tp, spdlog::source_loc{}, lvl, format_record(rec));
      ++n;
    }
    const std::uint64_t drops = src.logger->dropped();
    if (drops != src.reported_drops) {
      logger->warn("real-time log ring full: {} records dropped", drops - src.reported_drops);
      src.reported_drops = drops;
    }
  }
  return n;
}

void LogDrain::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load(std::memory_order_acquire)) {
      drain_once();
      std::this_thread::sleep_for(period_);
    }
    drain_once();
  });
}

void LogDrain::stop() {
  if (!running_.exchange(false)) {
    return;
  }
  if (thread_.joinable()) thread_.join();
}

}  // namespace seamtrack::log
