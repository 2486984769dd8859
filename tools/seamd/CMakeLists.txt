seamtrack_tool(seamd SOURCES main.cpp DEPS seamtrack_runtime CLI11::CLI11 PkgConfig::SYSTEMD)
set_property(SOURCE main.cpp APPEND PROPERTY COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-null-dereference>)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/seamd.service DESTINATION lib/systemd/system)
