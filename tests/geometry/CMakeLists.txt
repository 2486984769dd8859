seamtrack_test(geometry_tests
  SOURCES camera_test.cpp triangulation_test.cpp jacobian_test.cpp servo_model_test.cpp pose_test.cpp
  DEPS seamtrack_geometry seamtrack_config OpenCV::core OpenCV::calib3d
  LABELS geometry)
