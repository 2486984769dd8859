seamtrack_test(robot_codec_tests SOURCES codec_test.cpp DEPS seamtrack_robot LABELS robot)
seamtrack_test(robot_link_tests SOURCES link_test.cpp DEPS seamtrack_robot LABELS robot)
seamtrack_test(robot_config_tests SOURCES robot_config_test.cpp DEPS seamtrack_robot LABELS robot)
# QEMU guest program (vcan0): built into bin/, not registered with CTest.
seamtrack_tool(vmtest-can SOURCES vmtest_can.cpp DEPS seamtrack_robot)
