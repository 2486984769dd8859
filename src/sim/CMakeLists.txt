seamtrack_stage(sim
  SOURCES scene.cpp seam_path.cpp profile.cpp renderer.cpp ground_truth_json.cpp stripe_stats.cpp
  DEPS seamtrack_geometry seamtrack_config nlohmann_json::nlohmann_json)
