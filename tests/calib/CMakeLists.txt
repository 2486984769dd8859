seamtrack_test(calib_tests SOURCES gain_check_test.cpp DEPS seamtrack_calib LABELS calib)
