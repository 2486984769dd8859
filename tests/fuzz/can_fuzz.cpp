// CAN frames into both decoders: 11 input bytes per frame (id, len, 8 data).
#include <cstdlib>
#include <cstring>

#include "seamtrack/robot/can_protocol.hpp"

using namespace seamtrack::robot;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  can::Ids ids;
  can::HostDecoder host(ids);
  can::GatewayDecoder gw(ids);
  for (std::size_t i = 0; i + 11 <= size; i += 11) {
    can_frame f{};
    // Mostly IDs inside our two blocks, so the fuzzer reaches the field checks.
    const std::uint32_t raw = std::uint32_t(data[i]) | std::uint32_t(data[i + 1]) << 8;
    f.can_id = raw & 0x8000 ? (raw & 0x7FF) | (raw & 0x4000 ? CAN_EFF_FLAG : 0) : 0x300 + (raw & 0xFF);
    f.len = data[i + 2] % 16;
    std::memcpy(f.data, data + i + 3, 8);
    const can::Decoded d = host.push(f);
    if (d == can::Decoded::ack && host.ack().result > can::AckResult::bad_crc) std::abort();
    if (gw.push(f) == can::GatewayEvent::move && !(gw.move().speed_mm_s > 0)) std::abort();
  }
  return 0;
}
