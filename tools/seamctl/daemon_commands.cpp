// seamctl status|stats|teach|start|stop|hold|resume|get|set|reload|log: talk to
// a running seamd over its status socket. For people by default, --json for scripts.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "seamtrack/runtime/status_server.hpp"

namespace seamctl {
namespace {

struct Options {
  std::string socket = "/run/seamd/seamd.sock";
  bool json = false;
  std::string key, value;
  int lines = 50;
};

void print_human(const std::string& cmd, const nlohmann::json& r) {
  if (cmd == "status") {
    std::printf("state:  %s\nreason: %s\n", r.value("state", "?").c_str(), r.value("reason", "?").c_str());
    std::printf("taught: %s", r.value("taught", false) ? "yes" : "no");
    if (r.contains("desired_pixel"))
      std::printf(" (desired image point %.2f, %.2f)", r["desired_pixel"][0].get<double>(),
                  r["desired_pixel"][1].get<double>());
    std::printf("\ncamera: %s\n", r.value("camera", "?").c_str());
    return;
  }
  if (cmd == "log") {
    for (const auto& l : r["lines"]) std::printf("%s\n", l.get<std::string>().c_str());
    return;
  }
  if (cmd == "stats") {
    std::printf("frames %llu (%.1f Hz), features found %llu missing %llu, commands %llu, holds %llu\n",
                static_cast<unsigned long long>(r["frames"].get<std::uint64_t>()), r["frame_rate_hz"].get<double>(),
                static_cast<unsigned long long>(r["features"]["found"].get<std::uint64_t>()),
                static_cast<unsigned long long>(r["features"]["missing"].get<std::uint64_t>()),
                static_cast<unsigned long long>(r["commands"].get<std::uint64_t>()),
                static_cast<unsigned long long>(r["holds"].get<std::uint64_t>()));
    std::printf("capture: dropped %llu, ring skipped %llu\n",
                static_cast<unsigned long long>(r["capture"]["dropped"].get<std::uint64_t>()),
                static_cast<unsigned long long>(r["ring"]["skipped"].get<std::uint64_t>()));
    std::printf("%-18s %8s %10s %10s %10s %10s\n", "latency", "count", "p50 us", "p99 us", "p99.9 us", "max us");
    for (const auto& [name, h] : r["latency"].items())
      std::printf("%-18s %8llu %10.1f %10.1f %10.1f %10.1f\n", name.c_str(),
                  static_cast<unsigned long long>(h["count"].get<std::uint64_t>()), h["p50_us"].get<double>(),
                  h["p99_us"].get<double>(), h.value("p999_us", 0.0), h["max_us"].get<double>());
    if (r.contains("servo_jitter"))
      std::printf("servo period jitter: p50 to p99 %.1f us, to max %.1f us (frame period %.1f us)\n",
                  r["servo_jitter"]["p50_to_p99_us"].get<double>(), r["servo_jitter"]["p50_to_max_us"].get<double>(),
                  r["servo_jitter"]["nominal_period_us"].get<double>());
    const auto& l = r["link"];
    std::printf("link: %s (%s), moves ok %llu failed %llu, retransmissions %llu, timeouts %llu\n",
                l["state"].get<std::string>().c_str(), l["reason"].get<std::string>().c_str(),
                static_cast<unsigned long long>(l["moves_ok"].get<std::uint64_t>()),
                static_cast<unsigned long long>(l["moves_failed"].get<std::uint64_t>()),
                static_cast<unsigned long long>(l["retransmissions"].get<std::uint64_t>()),
                static_cast<unsigned long long>(l["timeouts"].get<std::uint64_t>()));
    for (const auto& t : r["threads"])
      std::printf("thread %-14s %s %d%s\n", t["name"].get<std::string>().c_str(),
                  t["policy"].get<std::string>().c_str(), t["priority"].get<int>(),
                  t["degraded"].get<bool>() ? (" (asked " + t["requested_policy"].get<std::string>() + " " +
                                               std::to_string(t["requested_priority"].get<int>()) + ")")
                                                  .c_str()
                                            : "");
    return;
  }
  if (r.contains("value")) {
    std::printf("%s = %s\n", r.value("key", "").c_str(), r["value"].dump().c_str());
    return;
  }
  std::printf("%s\n", r.dump(2).c_str());
}

}  // namespace

std::function<int()> add_daemon_commands(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto chosen = std::make_shared<std::string>();
  app.add_option("--socket", o->socket, "seamd's status socket")->envname("SEAMD_SOCKET");
  app.add_flag("--json", o->json, "print the reply as JSON");
  const auto add = [&](const char* name, const char* help) {
    CLI::App* c = app.add_subcommand(name, help);
    c->callback([chosen, name] { *chosen = name; });
    return c;
  };
  add("status", "state and the reason for it");
  add("stats", "rates, drops, latency histograms, link, threads");
  add("teach", "record the desired image point (arc off, torch placed)");
  add("start", "start tracking");
  add("stop", "stop tracking (robot held)");
  add("hold", "hold the robot");
  add("resume", "resume tracking after a hold");
  add("get", "read a setting")->add_option("key", o->key, "e.g. control.kp")->required();
  CLI::App* set = add("set", "change a live setting (applied at the next frame)");
  set->add_option("key", o->key, "e.g. control.kp")->required();
  set->add_option("value", o->value, "YAML value, e.g. 0.4 or [0.5,0.5,0.3]")->required();
  add("reload", "re-read the config file (live keys only)");
  add("log", "recent log lines")->add_option("-n,--lines", o->lines, "how many");
  return [o, chosen]() -> int {
    if (chosen->empty()) return -1;
    nlohmann::json req{{"cmd", *chosen}};
    if (*chosen == "get" || *chosen == "set") req["key"] = o->key;
    if (*chosen == "set") req["value"] = o->value;
    if (*chosen == "log") req["lines"] = o->lines;
    const nlohmann::json r = seamtrack::runtime::status_request(o->socket, req);
    if (o->json) std::cout << r.dump() << "\n";
    if (!r.value("ok", false)) {
      if (!o->json) std::fprintf(stderr, "seamctl: %s\n", r.value("error", "request failed").c_str());
      return 1;
    }
    if (!o->json) print_human(*chosen, r);
    return 0;
  };
}

}  // namespace seamctl
