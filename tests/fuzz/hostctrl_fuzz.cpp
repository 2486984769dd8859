// Host-control text: the line splitter and every reply and request parser.
#include <cstdlib>

#include "seamtrack/robot/hostctrl.hpp"

using namespace seamtrack::robot;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hostctrl::LineAssembler lines;
  for (std::size_t i = 0; i < size; ++i) {
    if (lines.push(char(data[i])) != hostctrl::LineAssembler::Push::line) continue;
    const std::string_view l = lines.line();
    if (l.size() > hostctrl::LineAssembler::kMaxLine) std::abort();
    const hostctrl::Reply r = hostctrl::parse_reply(l);
    Position p;
    Status s;
    Move m;
    int fields = 0, ka = 0;
    bool on = false;
    std::size_t n = 0;
    hostctrl::Command c;
    if (r.kind == hostctrl::ReplyKind::data) {
      hostctrl::parse_rposc(r.text, p);
      hostctrl::parse_rstats(r.text, s);
    }
    if (hostctrl::parse_imov(l, m, fields) == ControllerCode::ok && !(m.speed_mm_s > 0)) std::abort();
    hostctrl::parse_connect(l, ka);
    hostctrl::parse_request_line(l, c, n);
    hostctrl::parse_on_off(l, on);
  }
  return 0;
}
