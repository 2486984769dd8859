seamtrack_stage(runtime SOURCES realtime.cpp histogram.cpp
  DEPS seamtrack_common seamtrack_log seamtrack_config Threads::Threads)
