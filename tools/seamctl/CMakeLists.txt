# seamctl: one source file per subcommand group; main.cpp only dispatches.
seamtrack_tool(seamctl SOURCES main.cpp robot_command.cpp daemon_commands.cpp
  DEPS seamtrack_robot seamtrack_runtime seamtrack_config CLI11::CLI11)
# GCC 12 reports a false -Wnull-dereference inside libstdc++'s vector<string>
# relocation as inlined from CLI11's argument parsing.
# (Source options follow the target's, so this one wins.)
set_property(SOURCE main.cpp robot_command.cpp daemon_commands.cpp APPEND PROPERTY COMPILE_OPTIONS
  $<$<CXX_COMPILER_ID:GNU>:-Wno-null-dereference>)
