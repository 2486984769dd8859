seamtrack_stage(config SOURCES node.cpp sensor_config.cpp config.cpp vision_config.cpp
  DEPS seamtrack_common seamtrack_log seamtrack_geometry yaml-cpp)
