// seamctl subcommand groups. Each adds itself to the app and runs when chosen.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace seamctl {

// Registers `seamctl robot ...`; the returned function runs the chosen action
// and gives the exit code.
std::function<int()> add_robot_command(CLI::App& app);

// Registers the daemon commands (status, stats, teach, ...) and --socket/--json;
// the returned function runs the chosen one (-1 when none was chosen).
std::function<int()> add_daemon_commands(CLI::App& app);

}  // namespace seamctl
