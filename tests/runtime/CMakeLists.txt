seamtrack_test(runtime_tests
  SOURCES frame_ring_test.cpp mailbox_test.cpp histogram_test.cpp realtime_test.cpp status_server_test.cpp
  DEPS seamtrack_runtime LABELS "runtime;tsan")
