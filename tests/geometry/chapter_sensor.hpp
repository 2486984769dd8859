// The chapter's §6.3 sensor, shared by the geometry tests.
#pragma once

#include "seamtrack/config/sensor_config.hpp"

namespace seamtrack::testing {
inline geometry::SensorModel chapter_model() { return config::chapter_sensor().model(); }
}  // namespace seamtrack::testing
