seamtrack_test(control_tests SOURCES safety_test.cpp hybrid_servo_test.cpp
  DEPS seamtrack_control seamtrack_config LABELS control)
