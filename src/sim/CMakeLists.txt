seamtrack_stage(sim
  SOURCES scene.cpp seam_path.cpp profile.cpp renderer.cpp renderer_draw.cpp renderer_truth.cpp ground_truth_json.cpp stripe_stats.cpp random_scene.cpp
  DEPS seamtrack_geometry seamtrack_config nlohmann_json::nlohmann_json)
# sqrt without errno and the full vectoriser cost model, so the per-row loops of
# the frame composition vectorise (GCC 12 at -O2 refuses loops needing alias checks).
target_compile_options(seamtrack_sim PRIVATE -fno-math-errno
  $<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>)
