seamtrack_stage(vision
  SOURCES result.cpp line_fit.cpp stripe.cpp stripe_profile.cpp features.cpp pipeline.cpp overlay.cpp report.cpp
  DEPS seamtrack_common seamtrack_config seamtrack_geometry OpenCV::core OpenCV::imgproc)
