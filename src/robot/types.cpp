#include "seamtrack/robot/types.hpp"

namespace seamtrack::robot {

const char* to_string(ControllerCode code) noexcept {
  switch (code) {
    case ControllerCode::ok: return "ok";
    case ControllerCode::manipulator_operating: return "manipulator operating (0x2010)";
    case ControllerCode::hold_pendant: return "hold by programming pendant (0x2020)";
    case ControllerCode::hold_panel: return "hold by playback panel (0x2030)";
    case ControllerCode::hold_external: return "external hold (0x2040)";
    case ControllerCode::hold_command: return "command hold (0x2050)";
    case ControllerCode::alarm: return "error/alarm occurring (0x2060)";
    case ControllerCode::servo_off: return "servo off (0x2070)";
    case ControllerCode::incorrect_mode: return "incorrect mode (0x2080)";
    case ControllerCode::remote_not_set: return "command remote not set (0x2100)";
    case ControllerCode::turn_on_servo: return "turn on the servo power (0x3010)";
    case ControllerCode::servo_cannot_on: return "servo power cannot be turned on (0x3450)";
    case ControllerCode::undefined_command: return "undefined command (0xA000)";
    case ControllerCode::instance_error: return "instance error (0xA001)";
    case ControllerCode::attribute_error: return "attribute error (0xA002)";
    case ControllerCode::data_prohibited: return "data use prohibited (0xB002)";
    case ControllerCode::data_size_error: return "requiring data size error (0xB003)";
    case ControllerCode::data_out_of_range: return "data out of range (0xB004)";
    case ControllerCode::group_error: return "control group setting error (0xB008)";
    case ControllerCode::speed_error: return "speed setting error (0xB009)";
    case ControllerCode::coord_error: return "operation coordinate setting error (0xB00B)";
    case ControllerCode::format_header_size: return "format error: header size (0xE4A5)";
    case ControllerCode::format_identifier: return "format error: identifier (0xE4A6)";
    case ControllerCode::format_size: return "format error: frame size (0xE4A7)";
  }
  return "unknown controller code";
}

RejectPolicy policy_for(ControllerCode code) noexcept {
  switch (code) {
    case ControllerCode::manipulator_operating: return RejectPolicy::retry_later;
    case ControllerCode::format_header_size:
    case ControllerCode::format_identifier:
    case ControllerCode::format_size: return RejectPolicy::link_fault;
    default: return RejectPolicy::report;
  }
}

ControllerCode code_from_decimal(unsigned decimal) noexcept {
  // "2010" -> 0x2010: the digits are the hex nibbles.
  unsigned v = 0, shift = 0;
  for (int i = 0; i < 4; ++i, decimal /= 10, shift += 4) v |= (decimal % 10) << shift;
  return static_cast<ControllerCode>(v);
}

unsigned code_to_decimal(ControllerCode code) noexcept {
  unsigned v = static_cast<unsigned>(code), out = 0, mul = 1;
  for (int i = 0; i < 4; ++i, v >>= 4, mul *= 10) out += (v & 0xF) % 10 * mul;
  return out;
}

}  // namespace seamtrack::robot
