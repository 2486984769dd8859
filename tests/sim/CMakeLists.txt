seamtrack_test(sim_tests
  SOURCES scene_test.cpp seam_path_test.cpp renderer_test.cpp disturbances_test.cpp no_alloc_test.cpp
          stripe_stats_test.cpp joint_truth_test.cpp random_scene_test.cpp
  DEPS seamtrack_alloc_counter seamtrack_sim
  LABELS sim)
