# seamctl: one source file per subcommand group; main.cpp only dispatches.
seamtrack_tool(seamctl SOURCES main.cpp robot_command.cpp daemon_commands.cpp
  DEPS seamtrack_robot seamtrack_runtime seamtrack_config CLI11::CLI11)
# GCC 12 reports a false -Wnull-dereference inside libstdc++'s vector<string>
# relocation as inlined from CLI11's argument parsing.
# (A target option, not a source one: sources with their own options leave the unity batch.)
target_compile_options(seamctl PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-null-dereference>)
