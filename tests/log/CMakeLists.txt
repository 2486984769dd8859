seamtrack_test(log_tests SOURCES rt_log_test.cpp DEPS seamtrack_log LABELS "log;tsan")
