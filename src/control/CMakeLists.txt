seamtrack_stage(control SOURCES hybrid_servo.cpp safety.cpp DEPS seamtrack_geometry)
