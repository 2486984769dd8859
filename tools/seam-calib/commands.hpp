#pragma once

#include <CLI/App.hpp>

namespace seamtrack::tools {
// Each add_* registers a subcommand whose callback runs it and sets the exit code.
void add_check_gains(CLI::App& app);
int exit_code();
void set_exit_code(int code);
}  // namespace seamtrack::tools
