// The `sensor:` section: image size, intrinsics, distortion, laser plane, hand-eye.
#pragma once

#include <string>
#include <vector>

#include "seamtrack/config/node.hpp"
#include "seamtrack/geometry/sensor_model.hpp"

namespace seamtrack::config {

struct SensorConfig {
  int width = 768;
  int height = 576;
  geometry::Intrinsics intrinsics{2663.8, 2655.9, 445.7, 321.0};
  geometry::Distortion distortion{};
  geometry::LaserPlane laser_plane{-0.000862, 0.004382, -0.004470};
  geometry::Pose hand_eye = geometry::Pose::Identity();  // eTc, mm

  geometry::SensorModel model() const;
};

// The chapter's §6.3 sensor (eMc as printed there, re-orthonormalised).
SensorConfig chapter_sensor();

// Parses a `sensor:` map; notes (such as a re-orthonormalised rotation) are appended.
SensorConfig parse_sensor(const Node& node, std::vector<std::string>& notes);

// Rotation tolerance: orthonormal within this is accepted (and re-orthonormalised).
inline constexpr double kRotationTolerance = 1e-3;

// Parses a 4x4 homogeneous rigid transform [[r r r t] x3, [0 0 0 1]].
geometry::Pose parse_rigid_transform(const Node& node, std::vector<std::string>& notes);

}  // namespace seamtrack::config
