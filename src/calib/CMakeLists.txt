seamtrack_stage(calib SOURCES gain_check.cpp DEPS seamtrack_geometry seamtrack_config)
