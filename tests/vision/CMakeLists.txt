seamtrack_test(vision_tests
  SOURCES stripe_test.cpp line_fit_test.cpp features_test.cpp vision_config_test.cpp pipeline_test.cpp
  DEPS seamtrack_alloc_counter seamtrack_vision seamtrack_config OpenCV::core
  LABELS vision)
# Accuracy and allocation tests on the simulator's frames and ground truth.
seamtrack_test(vision_sim_tests
  SOURCES accuracy_test.cpp groove_test.cpp joint_family_test.cpp multi_pass_test.cpp no_alloc_sim_test.cpp
          stripe_profile_test.cpp centre_line_fidelity_test.cpp validity_test.cpp
  DEPS seamtrack_alloc_counter seamtrack_vision seamtrack_vision_eval seamtrack_sim seamtrack_config OpenCV::core
  LABELS vision)
# The real frames are test data outside the product (their licence is unclear): read
# in place, the tests skip when the directory is absent.
set(SEAMTRACK_REAL_STRIPES_DIR "${PROJECT_SOURCE_DIR}/../shared/data/real-stripes" CACHE PATH
    "real laser-stripe frames for vision_real_tests (skipped when absent)")
seamtrack_test(vision_real_tests
  SOURCES real_frames_test.cpp
  DEPS seamtrack_vision seamtrack_config OpenCV::core OpenCV::imgcodecs
  LABELS vision)
target_compile_definitions(vision_real_tests PRIVATE SEAMTRACK_REAL_STRIPES_DIR="${SEAMTRACK_REAL_STRIPES_DIR}")
# The extractor on random simulator scenes: the evaluation tool (the docs' tables) and,
# with a few scenes per joint, a test.
add_library(seamtrack_vision_eval STATIC random_eval.cpp centre_line_score.cpp)
target_link_libraries(seamtrack_vision_eval PUBLIC seamtrack_options seamtrack_vision seamtrack_sim OpenCV::core)
add_executable(vision_random_eval random_eval_main.cpp)
target_link_libraries(vision_random_eval PRIVATE seamtrack_vision_eval CLI11::CLI11)
seamtrack_test(vision_random_tests
  SOURCES random_eval_test.cpp
  DEPS seamtrack_vision_eval
  LABELS vision)
