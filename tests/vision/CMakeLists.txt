seamtrack_test(vision_tests
  SOURCES alloc_counter.cpp stripe_test.cpp line_fit_test.cpp features_test.cpp vision_config_test.cpp pipeline_test.cpp
  DEPS seamtrack_vision seamtrack_config OpenCV::core
  LABELS vision)
