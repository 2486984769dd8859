// Internal to up6-sim: one protocol's controller side, and its delayed outbox.
#pragma once

#include <netinet/in.h>

#include <algorithm>
#include <vector>

#include "seamtrack/robot/sim.hpp"

namespace seamtrack::robot::sim {

class Server;

class Outbox {
public:
  struct Item {
    TimePoint due{};
    std::vector<std::uint8_t> bytes;
    sockaddr_in to{};
    bool has_to = false;
    bool close_after = false;
  };
  // Applies drop / corrupt / delay / reorder / duplicate from the server's faults.
  void push(Server& s, std::span<const std::uint8_t> bytes, const sockaddr_in* to, bool datagram, TimePoint now);
  void push_item(const Item& it) {
    Item c = it;
    c.due = std::max(c.due, last_due_);
    last_due_ = c.due;
    items_.push_back(c);
  }
  TimePoint next_due() const;
  template <typename F>
  void flush(TimePoint now, F&& send) {
    while (!items_.empty() && items_.front().due <= now) {
      Item it = std::move(items_.front());
      items_.erase(items_.begin());
      send(it);
    }
  }
  void clear() { items_.clear(); }

private:
  std::vector<Item> items_;
  TimePoint last_due_{};
};

class Server {
public:
  explicit Server(Simulator& sim) : sim_(sim) {}
  virtual ~Server() = default;
  virtual int poll_fds(int* out) = 0;  // up to 2
  virtual void on_ready(int fd, TimePoint now) = 0;
  virtual void on_timer(TimePoint now) = 0;
  virtual TimePoint next_deadline() const { return outbox_.next_due(); }

  Faults& faults();
  SimStats& stats();
  Model& model();

protected:
  static sockaddr_in to_sockaddr(const Endpoint& e);
  static Endpoint bound_endpoint(int fd);
  ControllerCode execute_move(const Move& m, TimePoint now);
  template <typename F>
  void flush(TimePoint now, F&& send) {
    outbox_.flush(now, send);
  }

  Simulator& sim_;
  Outbox outbox_;
};

}  // namespace seamtrack::robot::sim
