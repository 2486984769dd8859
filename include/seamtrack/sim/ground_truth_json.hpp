// Ground truth as one JSON object per frame (the JSON-lines file of seam-render).
// Pixels in OpenCV convention; mm; poses as a row-major 4x4 w_T_e and as
// [x, y, z, roll, pitch, yaw] with the angles in degrees (Rz(yaw) Ry(pitch) Rx(roll)).
#pragma once

#include <nlohmann/json.hpp>

#include "seamtrack/sim/random_scene.hpp"
#include "seamtrack/sim/renderer.hpp"

namespace seamtrack::sim {

nlohmann::json to_json(const FeaturePoint& p);
nlohmann::json to_json(const GroundTruth& gt, RenderStatus status, bool with_centre_line = true);
// A scene's joint parameters (those its type uses), optics and disturbances, in the
// scene file's keys and units (degrees, mm).
nlohmann::json to_json(const JointSpec& j);
nlohmann::json to_json(const Scene& s);
nlohmann::json to_json(const RandomDraw& d);

}  // namespace seamtrack::sim
