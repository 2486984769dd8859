seamtrack_test(control_tests SOURCES safety_test.cpp hybrid_servo_test.cpp
  DEPS seamtrack_control seamtrack_config LABELS control)
# Closed-loop welds: simulator frames from the robot's pose, the real vision pipeline.
seamtrack_test(control_loop_tests SOURCES closed_loop.cpp closed_loop_test.cpp
  DEPS seamtrack_control seamtrack_sim seamtrack_vision seamtrack_calib seamtrack_config LABELS control)
