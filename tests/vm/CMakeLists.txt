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

seamtrack_vmtest(v4l2 SOURCES v4l2/vivid.cpp v4l2/v4l2_vmtest.cpp DEPS seamtrack_capture seamtrack_runtime seamtrack_sim Threads::Threads)
seamtrack_vmtest(rt SOURCES rt/rt_vmtest.cpp DEPS seamtrack_runtime Threads::Threads)
