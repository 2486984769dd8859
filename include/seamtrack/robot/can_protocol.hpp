// The seamtrack CAN gateway mapping (docs/protocol-can.md): classic 8-byte CAN
// frames between the host and a CAN gateway in front of the UP6 controller.
// Pure codec on struct can_frame; the socket lives in can_channel.
#pragma once

#include <cstdint>
#include <span>

#include <linux/can.h>

#include "seamtrack/robot/types.hpp"

namespace seamtrack::robot::can {

struct Ids {
  std::uint32_t host_base = 0x300;     // host -> gateway: +0..+4
  std::uint32_t gateway_base = 0x380;  // gateway -> host: +0..+6
};
namespace off {
inline constexpr std::uint32_t kMoveT = 0, kMoveR = 1, kMoveGo = 2, kCommand = 3, kHostBeat = 4;
inline constexpr std::uint32_t kAck = 0, kStatus = 1, kPosXY = 2, kPosZRx = 3, kPosRyRz = 4, kPosEnd = 5,
                               kGatewayBeat = 6;
}  // namespace off
// Both bases must be multiples of 8 so one mask filter covers each block.
inline constexpr std::uint32_t kFilterMask = 0x7F8;

enum class Op : std::uint8_t { hold_on = 1, hold_off, servo_on, servo_off, alarm_reset, read_status, read_position };
enum class AckKind : std::uint8_t { move = 0, command = 1 };
enum class AckResult : std::uint8_t { accepted = 0, duplicate = 1, rejected = 2, bad_crc = 3 };

// Per-move fixed point: i16 um (+-32.767 mm) and i16 0.001 deg (+-32.767 deg).
inline constexpr double kMaxTranslationMm = 32.767;
inline constexpr double kMaxRotationDeg = 32.767;

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0xFFFF) noexcept;  // CCITT-FALSE

// Host side. encode_move fills three frames; false when a component is out of range.
bool encode_move(const Ids& ids, std::uint8_t seq, const Move& m, can_frame out[3]) noexcept;
void encode_command(const Ids& ids, std::uint8_t seq, Op op, can_frame& out) noexcept;
void encode_host_beat(const Ids& ids, std::uint8_t counter, can_frame& out) noexcept;

struct Ack {
  std::uint8_t seq = 0;
  AckKind kind = AckKind::move;
  AckResult result = AckResult::accepted;
  std::uint16_t code = 0;  // HSES added-status numbering
};
struct StatusFrame {
  std::uint8_t seq = 0;
  Status status;
  std::uint8_t last_move_seq = 0;
};
struct GatewayBeat {
  std::uint8_t counter = 0;
  std::uint8_t flags = 0;  // bit0 held, bit1 servo on, bit2 alarm, bit3 held by the watchdog
};

enum class Decoded : std::uint8_t { ignored, bad, ack, status, position_part, position, gateway_beat };

// Assembles the gateway's frames. Position arrives as three parts plus an end
// frame carrying the sequence and the CRC of the parts.
class HostDecoder {
public:
  explicit HostDecoder(Ids ids) noexcept : ids_(ids) {}
  Decoded push(const can_frame& f) noexcept;
  const Ack& ack() const noexcept { return ack_; }
  const StatusFrame& status() const noexcept { return status_; }
  const Position& position() const noexcept { return position_; }
  std::uint8_t position_seq() const noexcept { return position_seq_; }
  const GatewayBeat& beat() const noexcept { return beat_; }

private:
  Ids ids_;
  Ack ack_;
  StatusFrame status_;
  GatewayBeat beat_;
  std::uint8_t parts_[24] = {};
  std::uint8_t have_parts_ = 0;  // bit per part
  Position position_;
  std::uint8_t position_seq_ = 0;
};

// Gateway side (up6-sim): assembles MOVE_T/R/GO, decodes commands and beats.
enum class GatewayEvent : std::uint8_t { ignored, bad, move, move_bad_crc, command, host_beat };
class GatewayDecoder {
public:
  explicit GatewayDecoder(Ids ids) noexcept : ids_(ids) {}
  GatewayEvent push(const can_frame& f) noexcept;
  std::uint8_t seq() const noexcept { return seq_; }
  std::uint16_t move_crc() const noexcept { return move_crc_; }
  const Move& move() const noexcept { return move_; }
  Op op() const noexcept { return op_; }

private:
  Ids ids_;
  can_frame t_{}, r_{};
  bool have_t_ = false, have_r_ = false;
  std::uint8_t seq_ = 0;
  std::uint16_t move_crc_ = 0;
  Move move_;
  Op op_ = Op::read_status;
};

void encode_ack(const Ids& ids, const Ack& a, can_frame& out) noexcept;
void encode_status(const Ids& ids, const StatusFrame& s, can_frame& out) noexcept;
void encode_position(const Ids& ids, std::uint8_t seq, const Position& p, can_frame out[4]) noexcept;
void encode_gateway_beat(const Ids& ids, const GatewayBeat& b, can_frame& out) noexcept;

}  // namespace seamtrack::robot::can
