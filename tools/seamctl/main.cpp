// seamctl: commissioning and control. Subcommand groups live in their own files
// (robot_command.cpp; daemon commands are added the same way).
#include <cstdio>
#include <exception>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"seamctl: seamtrack control and commissioning"};
  app.require_subcommand(1);
  const auto robot = seamctl::add_robot_command(app);
  const auto daemon = seamctl::add_daemon_commands(app);
  CLI11_PARSE(app, argc, argv);
  try {
    if (app.got_subcommand("robot")) return robot();
    const int rc = daemon();
    if (rc >= 0) return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seamctl: %s\n", e.what());
    return 1;
  }
  return 2;
}
