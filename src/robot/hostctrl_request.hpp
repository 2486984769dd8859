// A channel request in the host-control command set: the TCP and the serial
// (BSC) channels speak the same commands, only the framing differs.
#pragma once

#include "seamtrack/robot/channel.hpp"
#include "seamtrack/robot/hostctrl.hpp"

namespace seamtrack::robot {

inline hostctrl::Command hostctrl_command(const Request& r) noexcept {
  using hostctrl::Command;
  switch (r.kind) {
    case Request::Kind::move: return Command::imov;
    case Request::Kind::status: return Command::rstats;
    case Request::Kind::position: return Command::rposc;
    case Request::Kind::hold: return Command::hold;
    case Request::Kind::servo: return Command::svon;
    case Request::Kind::reset: return Command::reset;
  }
  return Command::rstats;
}

inline hostctrl::CommandArgs hostctrl_args(const Request& r) noexcept {
  hostctrl::CommandArgs a;
  a.move = r.move;
  a.on = r.on;
  return a;
}

}  // namespace seamtrack::robot
