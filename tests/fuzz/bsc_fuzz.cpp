// The BSC receiver state machine, and a whole link endpoint fed arbitrary
// bytes on a virtual clock: no crash, no over-long text, answers stay bounded.
#include <cstdlib>

#include "seamtrack/robot/bsc.hpp"

using namespace seamtrack::robot;

namespace {
struct CountingIo : bsc::Link::Io {
  std::size_t bytes = 0;
  void write(std::span<const std::uint8_t> b) noexcept override { bytes += b.size(); }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bsc::Receiver rx;
  for (std::size_t i = 0; i < size; ++i)
    if (rx.push(data[i]) == bsc::Receiver::Event::block && rx.text().size() > bsc::kMaxBlockText) std::abort();

  CountingIo io;
  bsc::Link link(io, {std::chrono::milliseconds(10), std::chrono::milliseconds(50), 3, 2}, size % 2 == 0);
  TimePoint now{};
  if (size > 0 && data[0] & 1) link.send("01,000", "RSTATS\r", now);
  for (std::size_t i = 0; i < size; i += 7) {
    link.on_bytes({data + i, std::min<std::size_t>(7, size - i)}, now);
    std::string_view h, t;
    while (link.take_message(h, t))
      if (h.size() != bsc::kHeaderLen || t.size() > bsc::kMaxMessage) std::abort();
    now += std::chrono::milliseconds(data[i] % 16);
    link.on_timer(now);
  }
  // Every input byte causes at most one short control answer or a retransmitted block.
  if (io.bytes > 64 + size * (bsc::kMaxBlock + 2)) std::abort();
  return 0;
}
