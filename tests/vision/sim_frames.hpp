// Simulator sequences for the vision tests and benchmark: one scene per joint
// type and disturbance level, rendered with ground truth.
#pragma once

#include <string>

#include "seamtrack/sim/renderer.hpp"
#include "seamtrack/vision/settings.hpp"

namespace seamtrack::test {

enum class Disturbance { clean, welding, realistic };
inline const char* to_string(Disturbance d) {
  return d == Disturbance::clean ? "clean" : d == Disturbance::welding ? "arc+spatter+reflection" : "realistic optics";
}

inline const char* sim_joint(vision::JointType j) {
  switch (j) {
    case vision::JointType::v_groove: return "{type: v_groove, included_angle_deg: 60, depth: 8}";
    case vision::JointType::butt: return "{type: butt, gap: 2, thickness: 6}";
    case vision::JointType::lap: return "{type: lap, thickness: 4}";
    case vision::JointType::fillet: return "{type: fillet, included_angle_deg: 90}";
    case vision::JointType::multi_pass:
      return "{type: multi_pass, included_angle_deg: 60, depth: 10, beads: {count: 2, fill: 4}}";
    case vision::JointType::outside_corner: return "{type: outside_corner, included_angle_deg: 90}";
    case vision::JointType::bevel: return "";  // the simulator's bevel joint: not yet
    case vision::JointType::automatic:
    case vision::JointType::none: break;  // not a scene's joint
  }
  return "";
}

// A straight seam, drifting sideways so the seam point moves across the image.
inline std::string scene_yaml(vision::JointType j, Disturbance d, int seed = 11) {
  std::string y = "name: vision-test\nseed: " + std::to_string(seed) + "\njoint: " + sim_joint(j) +
                  "\npath: {start: [0, 0, 0], heading_deg: 0, segments: [{line: 400}]}\n"
                  "motion: {speed: 10, fps: 25, start: 20, lateral_drift: 1.5}\n";
  if (d == Disturbance::realistic)
    y += "optics: {preset: realistic}\n";
  else
    y += "optics: {fwhm_px: 3.0, peak: 200, read_noise: 1.0}\n";
  if (d == Disturbance::welding)
    y += "disturbances: {arc: {enabled: true}, spatter: {enabled: true}, reflection: {enabled: true}}\n";
  return y;
}

}  // namespace seamtrack::test
