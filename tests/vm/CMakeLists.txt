# Guest tests: executables named vmtest-<name> in <build>/bin, run inside the QEMU
# guest by tests/vm/run.sh (they need vivid, vcan, SCHED_FIFO). Not registered
# with CTest: the host has no such devices.
function(seamtrack_vmtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(vmtest-${name} ${ARG_SOURCES})
  target_link_libraries(vmtest-${name} PRIVATE seamtrack_options ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  # The source tree is visible in the guest at the same path.
  target_compile_definitions(vmtest-${name} PRIVATE SEAMTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# vivid control and simulator frames for the loopback, shared by the V4L2 and seamd tests.
add_library(seamtrack_vmtest_vivid STATIC v4l2/vivid.cpp v4l2/sim_frames.cpp)
target_include_directories(seamtrack_vmtest_vivid PUBLIC v4l2)
target_link_libraries(seamtrack_vmtest_vivid PUBLIC seamtrack_options seamtrack_sim seamtrack_config Threads::Threads)
target_compile_definitions(seamtrack_vmtest_vivid PRIVATE SEAMTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

seamtrack_vmtest(v4l2 SOURCES v4l2/v4l2_vmtest.cpp
  DEPS seamtrack_vmtest_vivid seamtrack_capture seamtrack_runtime seamtrack_vision Threads::Threads)
seamtrack_vmtest(rt SOURCES rt/rt_vmtest.cpp DEPS seamtrack_runtime Threads::Threads)
# seamd itself (rt.enforce, vivid loopback, up6-sim on vcan0), driven through seamctl.
seamtrack_vmtest(seamd SOURCES seamd/seamd_vmtest.cpp DEPS seamtrack_vmtest_vivid seamtrack_runtime Threads::Threads)
add_dependencies(vmtest-seamd seamd seamctl up6-sim)
