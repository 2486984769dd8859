seamtrack_stage(runtime SOURCES realtime.cpp histogram.cpp status_server.cpp tracker_state.cpp
  DEPS seamtrack_common seamtrack_log seamtrack_config nlohmann_json::nlohmann_json Threads::Threads)
