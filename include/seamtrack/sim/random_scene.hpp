// Random scenes: one still frame's worth (frames = 1) of a joint from the catalogue, its
// parameters, the sensor's pose, the stripe optics and welding disturbances drawn from the
// distributions in docs/simulator.md ("Random scenes"). A scene is identified by
// (set seed, index): the same pair and options give the same scene on every run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "seamtrack/sim/scene.hpp"

namespace seamtrack::sim {

struct RandomSceneOptions {
  std::optional<JointType> joint;  // draw only this type (default: every type, negatives at negative_rate)
  bool disturbances = true;        // false: clean scenes (optics drawn, no welding disturbance)
  double negative_rate = 0.1;      // share of flat and step scenes (no joint) when joint is unset
};

// What was drawn, for binning results (the full parameters are in the Scene).
struct RandomDraw {
  std::uint64_t set_seed = 0, index = 0;
  JointType joint = JointType::v_groove;
  std::string family;  // catalogue family, as the extractor spells it (family(joint))
  double fwhm_px = 0, skew = 1, tilt_deg = 0, roll_deg = 0, standoff_mm = 0, lateral_mm = 0;
  double arc_intensity = 0;  // arc core grey level, 0 when off
  bool arc = false, arc_beside = false, spatter = false, smoke = false, reflection = false, dropout = false,
       dirt = false, scrap = false;
  bool disturbed() const noexcept { return arc || spatter || smoke || reflection || dropout || dirt || scrap; }
};

struct RandomScene {
  Scene scene;
  RandomDraw draw;
};

RandomScene draw_random_scene(std::uint64_t set_seed, std::uint64_t index, const RandomSceneOptions& options = {});
inline Scene random_scene(std::uint64_t set_seed, std::uint64_t index, const RandomSceneOptions& options = {}) {
  return draw_random_scene(set_seed, index, options).scene;
}

}  // namespace seamtrack::sim
