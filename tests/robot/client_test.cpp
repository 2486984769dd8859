// The transport-independent client on a virtual clock with a scripted channel:
// link state and its reasons, retry rules, and the dead-link deadline, exactly
// (the kernel-path tests in link_test.cpp cannot time these without a clock).
#include <gtest/gtest.h>

#include <deque>
#include <memory>
#include <utility>
#include <vector>

#include "seamtrack/robot/client.hpp"

using namespace seamtrack::robot;
using std::chrono::milliseconds;

namespace {

struct Wire {
  struct Sent {
    Request request;
    bool retransmission;
    TimePoint at;
  };
  std::vector<Sent> sent;
  std::deque<Completion> answers;  // delivered at the next on_timer
  SendResult next_send = SendResult::sent;
  bool moves_retransmittable = true;
  int corrupt = 0;  // answers that fail validation, counted by the channel at the next on_timer
  int abandoned = 0;
};

class ScriptedChannel : public Channel {
public:
  explicit ScriptedChannel(Wire& w) : w_(w) {}
  const char* name() const noexcept override { return "scripted"; }
  int fd() const noexcept override { return -1; }
  SendResult send(const Request& r, bool retransmission, TimePoint now) noexcept override {
    if (w_.next_send == SendResult::sent) w_.sent.push_back({r, retransmission, now});
    return w_.next_send;
  }
  void on_readable(TimePoint) noexcept override {}
  bool take_completion(Completion& out) noexcept override {
    bad_answers_ += std::uint64_t(std::exchange(w_.corrupt, 0));
    if (w_.answers.empty()) return false;
    out = w_.answers.front();
    w_.answers.pop_front();
    return true;
  }
  bool may_retransmit(const Request& r) const noexcept override {
    return r.kind != Request::Kind::move || w_.moves_retransmittable;
  }
  void abandon() noexcept override { ++w_.abandoned; }

private:
  Wire& w_;
};

ClientOptions options() {
  ClientOptions o;
  o.timeout = milliseconds(40);
  o.retries = 2;
  o.busy_backoff = milliseconds(10);
  o.busy_retries = 3;
  o.link_timeout = milliseconds(400);
  o.probe_interval = milliseconds(100);
  return o;
}

struct Fixture {
  Wire wire;
  RobotClient client{std::make_unique<ScriptedChannel>(wire), options()};
  TimePoint now = TimePoint{} + std::chrono::seconds(10);
  std::vector<Result> results;

  void answer(Outcome o = Outcome::ok, ControllerCode c = ControllerCode::ok) {
    Completion x;
    x.outcome = o;
    x.code = c;
    wire.answers.push_back(x);
  }
  void step(Duration d = milliseconds(1)) {
    now += d;
    client.on_timer(now);
    collect();
  }
  void collect() {
    Result r;
    while (client.poll_result(r)) results.push_back(r);
  }
  // A status read answered at the first attempt: the way back up.
  std::uint32_t clean_status() {
    const std::uint32_t h = client.read_status(now);
    answer();
    step();
    return h;
  }
  const Result* result(std::uint32_t h) const {
    for (const auto& r : results)
      if (r.handle == h) return &r;
    return nullptr;
  }
  int sends_of(std::uint32_t h) const {
    int n = 0;
    for (const auto& s : wire.sent) n += s.request.handle == h;
    return n;
  }
};

Move small_move() {
  Move m;
  m.d[0] = 0.1;
  m.speed_mm_s = 10;
  return m;
}

}  // namespace

TEST(Client, LinkStateNamesItsReasons) {
  Fixture f;
  EXPECT_EQ(f.client.link_state(), LinkState::degraded);
  EXPECT_EQ(f.client.link_reason(), LinkReason::starting);

  // Answered at the first attempt: up.
  auto h = f.clean_status();
  ASSERT_NE(f.result(h), nullptr);
  EXPECT_EQ(f.client.link_state(), LinkState::up);
  EXPECT_EQ(f.client.link_reason(), LinkReason::none);

  // One timeout, then the retransmission (same request) is answered: degraded.
  h = f.client.submit_move(small_move(), f.now);
  f.step(milliseconds(40));
  ASSERT_EQ(f.sends_of(h), 2);
  EXPECT_TRUE(f.wire.sent.back().retransmission);
  f.answer();
  f.step();
  EXPECT_EQ(f.result(h)->outcome, Outcome::ok);
  EXPECT_EQ(f.result(h)->attempts, 2);
  EXPECT_EQ(f.client.link_state(), LinkState::degraded);
  EXPECT_EQ(f.client.link_reason(), LinkReason::retransmissions);

  // A clean answer clears it.
  h = f.clean_status();
  EXPECT_EQ(f.client.link_state(), LinkState::up);

  // A corrupt answer before the good one, even at the first attempt: the line
  // is damaging data. The next clean answer clears it.
  h = f.client.read_status(f.now);
  f.wire.corrupt = 1;
  f.answer();
  f.step();
  EXPECT_EQ(f.result(h)->outcome, Outcome::ok);
  EXPECT_EQ(f.result(h)->attempts, 1);
  EXPECT_EQ(f.client.link_state(), LinkState::degraded);
  EXPECT_EQ(f.client.link_reason(), LinkReason::bad_answers);
  EXPECT_STREQ(to_string(f.client.link_reason()), "invalid answers");
  h = f.clean_status();
  EXPECT_EQ(f.client.link_state(), LinkState::up);
  EXPECT_EQ(f.client.link_reason(), LinkReason::none);

  // Only corrupt answers, then the timeout: still named as invalid answers.
  h = f.client.read_status(f.now);
  for (int i = 0; i < 200 && !f.result(h); ++i) {
    f.wire.corrupt = 1;
    f.step();
  }
  ASSERT_NE(f.result(h), nullptr);
  EXPECT_EQ(f.result(h)->outcome, Outcome::timeout);
  EXPECT_EQ(f.client.link_state(), LinkState::degraded);
  EXPECT_EQ(f.client.link_reason(), LinkReason::bad_answers);
  h = f.clean_status();
  EXPECT_EQ(f.client.link_state(), LinkState::up);

  // 'Manipulator operating' is the controller being busy: resent as a new request
  // after the back-off, and the link stays up.
  h = f.client.submit_move(small_move(), f.now);
  f.answer(Outcome::rejected, ControllerCode::manipulator_operating);
  f.step();
  ASSERT_EQ(f.sends_of(h), 1);
  f.step(milliseconds(9));
  EXPECT_EQ(f.sends_of(h), 1);  // not before the back-off
  f.step(milliseconds(1));
  ASSERT_EQ(f.sends_of(h), 2);
  EXPECT_FALSE(f.wire.sent.back().retransmission);
  f.answer();
  f.step();
  EXPECT_EQ(f.result(h)->outcome, Outcome::ok);
  EXPECT_EQ(f.client.link_state(), LinkState::up);
  EXPECT_EQ(f.client.counters().busy_retries, 1u);

  // Any other refusal is reported, not resent, and is no link problem.
  h = f.client.submit_move(small_move(), f.now);
  f.answer(Outcome::rejected, ControllerCode::servo_off);
  f.step();
  EXPECT_EQ(f.result(h)->outcome, Outcome::rejected);
  EXPECT_EQ(f.result(h)->code, ControllerCode::servo_off);
  EXPECT_EQ(f.sends_of(h), 1);
  EXPECT_EQ(f.client.link_state(), LinkState::up);

  // A move the channel cannot resend safely (TCP, BSC): one transmission, then
  // 'unknown', never a second copy.
  f.wire.abandoned = 0;
  f.wire.moves_retransmittable = false;
  h = f.client.submit_move(small_move(), f.now);
  for (int i = 0; i < 60; ++i) f.step();  // past the timeout, before the idle probe
  ASSERT_NE(f.result(h), nullptr);
  EXPECT_EQ(f.result(h)->outcome, Outcome::unknown);
  EXPECT_EQ(f.sends_of(h), 1);
  EXPECT_EQ(f.wire.abandoned, 1);
  EXPECT_EQ(f.client.link_state(), LinkState::degraded);
  EXPECT_EQ(f.client.link_reason(), LinkReason::timeouts);
  f.wire.moves_retransmittable = true;
  h = f.clean_status();  // the probe-free way back up
  EXPECT_EQ(f.client.link_state(), LinkState::up);

  // Nothing could be sent (socket error): retried after the back-off, then not_sent.
  f.wire.next_send = SendResult::failed;
  h = f.client.submit_move(small_move(), f.now);
  for (int i = 0; i < 100 && !f.result(h); ++i) f.step();
  ASSERT_NE(f.result(h), nullptr);
  EXPECT_EQ(f.result(h)->outcome, Outcome::not_sent);
  EXPECT_EQ(f.result(h)->attempts, 3);  // 1 + retries
  EXPECT_EQ(f.client.link_state(), LinkState::degraded);
  EXPECT_EQ(f.client.link_reason(), LinkReason::not_sent);
}

TEST(Client, DeadLinkIsDeclaredAtTheLinkTimeoutAndHoldsFirstOnRecovery) {
  Fixture f;
  auto h = f.client.read_status(f.now);
  f.answer();
  f.step();
  ASSERT_EQ(f.client.link_state(), LinkState::up);
  const TimePoint last_answer = f.now;
  ASSERT_EQ(f.client.last_answer(), last_answer);

  // The link dies. Moves every 20 ms, as the servo loop sends them; nothing answers.
  f.step();
  const TimePoint first_unanswered = f.now;
  const TimePoint due = first_unanswered + options().link_timeout;
  std::vector<std::uint32_t> moves;
  moves.push_back(f.client.submit_move(small_move(), f.now));
  TimePoint down_at{};
  while (f.client.link_state() != LinkState::down && f.now < due + milliseconds(100)) {
    // The robot-I/O thread sleeps until next_deadline(): it must never be later
    // than the moment the link has to be declared down.
    EXPECT_LE(f.client.next_deadline(), due);
    f.step();
    if ((f.now - first_unanswered) % milliseconds(20) == Duration::zero())
      moves.push_back(f.client.submit_move(small_move(), f.now));
    if (f.client.link_state() == LinkState::down) down_at = f.now;
  }
  ASSERT_EQ(f.client.link_state(), LinkState::down);
  f.collect();
  EXPECT_EQ(down_at, due);  // not a millisecond before or after
  EXPECT_EQ(f.client.link_down_since(), due);
  EXPECT_EQ(f.client.link_reason(), LinkReason::no_answer);

  // Every move has a result the moment the link is down; queued ones were never sent.
  for (auto m : moves) {
    const Result* r = f.result(m);
    ASSERT_NE(r, nullptr) << "move " << m << " lost silently";
    EXPECT_FALSE(r->ok());
    if (f.sends_of(m) == 0) {
      EXPECT_EQ(r->outcome, Outcome::link_down);
    }
  }
  for (auto m : moves) EXPECT_LE(f.sends_of(m), options().retries + 1);
  // A move submitted while down fails at once and is never sent later.
  const auto late = f.client.submit_move(small_move(), f.now);
  f.collect();
  ASSERT_NE(f.result(late), nullptr);
  EXPECT_EQ(f.result(late)->outcome, Outcome::link_down);

  // While down only status probes go out, one per probe interval.
  const std::size_t sent_at_down = f.wire.sent.size();
  for (int i = 0; i < 250; ++i) f.step();
  ASSERT_GT(f.wire.sent.size(), sent_at_down);
  for (std::size_t i = sent_at_down; i < f.wire.sent.size(); ++i)
    EXPECT_EQ(f.wire.sent[i].request.kind, Request::Kind::status) << i;
  EXPECT_EQ(f.sends_of(late), 0);

  // The link returns: the probe is answered; HOLD ON goes out before anything else,
  // even a move that was queued behind it.
  for (const std::size_t n = f.wire.sent.size(); f.wire.sent.size() == n;) f.step();  // a fresh probe
  ASSERT_EQ(f.wire.sent.back().request.kind, Request::Kind::status);
  f.answer();
  f.step();
  const auto queued = f.client.read_position(f.now);
  ASSERT_EQ(f.wire.sent.back().request.kind, Request::Kind::hold);
  EXPECT_TRUE(f.wire.sent.back().request.on);
  EXPECT_EQ(f.client.link_state(), LinkState::down);  // up only once the hold is confirmed
  f.answer();
  f.step();
  EXPECT_EQ(f.client.link_state(), LinkState::up);
  EXPECT_EQ(f.client.link_reason(), LinkReason::recovered_held);
  EXPECT_EQ(f.client.counters().holds_sent, 1u);
  EXPECT_EQ(f.wire.sent.back().request.handle, queued);
  h = f.client.submit_move(small_move(), f.now);
  f.answer();  // the position read
  f.step();
  f.answer();
  f.step();
  EXPECT_EQ(f.result(h)->outcome, Outcome::ok);
  EXPECT_EQ(f.sends_of(h), 1);
}
