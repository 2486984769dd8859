#pragma once

#include <CLI/App.hpp>

namespace seamtrack::tools {
// Each add_* registers a subcommand whose callback runs it and sets the exit code.
void add_check_gains(CLI::App& app);
void add_camera(CLI::App& app);
void add_hand_eye(CLI::App& app);
void add_laser_plane(CLI::App& app);
void add_verify(CLI::App& app);
void add_simulate(CLI::App& app);  // and sweep
int exit_code();
void set_exit_code(int code);
}  // namespace seamtrack::tools
