seamtrack_test(vision_tests
  SOURCES stripe_test.cpp line_fit_test.cpp features_test.cpp vision_config_test.cpp pipeline_test.cpp
  DEPS seamtrack_alloc_counter seamtrack_vision seamtrack_config OpenCV::core
  LABELS vision)
# Accuracy and allocation tests on the simulator's frames and ground truth (issue 3).
if(TARGET seamtrack_sim)
  seamtrack_test(vision_sim_tests
    SOURCES accuracy_test.cpp no_alloc_sim_test.cpp
    DEPS seamtrack_alloc_counter seamtrack_vision seamtrack_sim seamtrack_config OpenCV::core
    LABELS vision)
endif()
