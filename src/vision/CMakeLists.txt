seamtrack_stage(vision
  SOURCES result.cpp line_fit.cpp stripe.cpp stripe_profile.cpp features.cpp
          temporal_minimum.cpp preprocess.cpp centre_line.cpp main_line.cpp second_difference.cpp
          geometric_centre.cpp corner_fit.cpp joint_measure.cpp joint_locator.cpp stripe_pieces.cpp
          groove_root.cpp v_groove_locator.cpp u_groove_locator.cpp bevel_locator.cpp butt_locator.cpp lap_locator.cpp fillet_locator.cpp multi_pass_locator.cpp
          joint_checks.cpp corner_joint.cpp outside_corner_locator.cpp
          profile_explainer.cpp seam_validator.cpp joint_classifier.cpp
          tracker.cpp pipeline.cpp overlay.cpp report.cpp
  DEPS seamtrack_common seamtrack_geometry OpenCV::core OpenCV::imgproc)
