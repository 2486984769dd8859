#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

#include "seamtrack/common/error.hpp"
#include "seamtrack/runtime/status_server.hpp"

using namespace seamtrack::runtime;
using nlohmann::json;

namespace {
std::string temp_socket() {
  return "/tmp/seamtrack-test-" + std::to_string(getpid()) + "-" +
         std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()) % 100000) + ".sock";
}

struct Fixture {
  std::atomic<int> handled{0};
  StatusServer server;
  explicit Fixture(std::size_t max_clients = 32)
      : server({temp_socket(), 0660, "", max_clients, 256, 64 * 1024}, [this](const json& req, const Peer& peer) {
          ++handled;
          return json{{"echo", req["cmd"]}, {"uid", peer.uid}, {"control", peer.may_control}};
        }) {
    server.start();
  }
};

int raw_connect(const std::string& path) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strcpy(a.sun_path, path.c_str());
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return -1;
  return fd;
}

std::string read_line(int fd) {
  std::string s;
  char c;
  while (read(fd, &c, 1) == 1 && c != '\n') s += c;
  return s;
}
}  // namespace

TEST(StatusServer, AnswersARequest) {
  Fixture f;
  const json r = status_request(f.server.path(), {{"cmd", "status"}});
  EXPECT_EQ(r["echo"], "status");
  EXPECT_EQ(r["ok"], true);
  EXPECT_EQ(r["uid"], getuid());
}

TEST(StatusServer, GarbageGetsAnErrorAndTheConnectionGoesOn) {
  Fixture f;
  const int fd = raw_connect(f.server.path());
  ASSERT_GE(fd, 0);
  const std::string lines = "this is not json\n[1,2]\n{\"cmd\": 5}\n{\"cmd\": \"stats\"}\n";
  ASSERT_EQ(write(fd, lines.data(), lines.size()), ssize_t(lines.size()));
  EXPECT_NE(read_line(fd).find("not JSON"), std::string::npos);
  EXPECT_NE(read_line(fd).find("string \\\"cmd\\\""), std::string::npos);
  EXPECT_NE(read_line(fd).find("string \\\"cmd\\\""), std::string::npos);
  EXPECT_EQ(json::parse(read_line(fd))["echo"], "stats");
  close(fd);
  EXPECT_EQ(f.server.counters().bad_requests, 3u);
}

TEST(StatusServer, OverlongLineIsRefusedAndClosed) {
  Fixture f;
  const int fd = raw_connect(f.server.path());
  const std::string big(5000, 'x');
  ASSERT_EQ(write(fd, big.data(), big.size()), ssize_t(big.size()));
  EXPECT_NE(read_line(fd).find("longer than 256"), std::string::npos);
  char c;
  EXPECT_EQ(read(fd, &c, 1), 0);  // closed by the server
  close(fd);
}

TEST(StatusServer, ClientThatNeverReadsIsDroppedOthersServed) {
  Fixture f;
  const int flood = raw_connect(f.server.path());
  const std::string req = "{\"cmd\":\"status\"}\n";
  std::string burst;
  for (int i = 0; i < 2000; ++i) burst += req;
  // Never read the replies: the server's queue for it overflows and it is dropped.
  std::size_t sent = 0;
  // Bounded by bytes, not time: a slow (sanitized) server still overflows at last.
  for (int round = 0; round < 4000 && f.server.counters().dropped_clients == 0; ++round) {
    const ssize_t n = send(flood, burst.data(), burst.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) sent += std::size_t(n);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(f.server.counters().dropped_clients, 1u) << "sent " << sent;
  EXPECT_EQ(status_request(f.server.path(), {{"cmd", "status"}})["ok"], true);
  close(flood);
}

TEST(StatusServer, ManyClientsAtOnce) {
  Fixture f;
  std::vector<std::thread> threads;
  std::atomic<int> ok{0};
  for (int i = 0; i < 16; ++i)
    threads.emplace_back([&] {
      for (int k = 0; k < 20; ++k)
        if (status_request(f.server.path(), {{"cmd", "stats"}})["ok"] == true) ++ok;
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), 16 * 20);
}

TEST(StatusServer, TooManyClientsAreTold) {
  Fixture f(2);
  const int a = raw_connect(f.server.path()), b = raw_connect(f.server.path());
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const int c = raw_connect(f.server.path());
  EXPECT_NE(read_line(c).find("too many clients"), std::string::npos);
  close(a);
  close(b);
  close(c);
}

TEST(StatusServer, ControlCommandsNeedPrivilege) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to act as an unprivileged peer";
  Fixture f;
  EXPECT_EQ(status_request(f.server.path(), {{"cmd", "hold"}})["ok"], true);  // root may
  // World-connectable for this test, then an unprivileged child asks.
  ASSERT_EQ(chmod(f.server.path().c_str(), 0666), 0);
  const pid_t child = fork();
  if (child == 0) {
    if (setgid(65534) != 0 || setuid(65534) != 0) _exit(10);
    try {
      const json held = status_request(f.server.path(), {{"cmd", "hold"}});
      const json status = status_request(f.server.path(), {{"cmd", "status"}});
      const bool denied = held["ok"] == false && held["error"].get<std::string>().find("permission denied") == 0;
      _exit(denied && status["ok"] == true ? 0 : 11);
    } catch (...) {
      _exit(12);
    }
  }
  int st = 0;
  waitpid(child, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0);
}

TEST(StatusServer, LiveSocketIsNotStolen) {
  Fixture f;
  StatusServer second({f.server.path(), 0660, "", 4, 256, 4096}, [](const json&, const Peer&) { return json{}; });
  EXPECT_THROW(second.start(), seamtrack::DeviceError);
}

TEST(StatusServer, UnreachableSocketExplains) {
  try {
    status_request("/tmp/seamtrack-no-such.sock", {{"cmd", "status"}}, 100);
    FAIL();
  } catch (const seamtrack::DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("is seamd running"), std::string::npos);
  }
}
