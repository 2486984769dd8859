// A simulator scene: workpiece (joint cross-section along a seam path), sensor,
// motion, stripe optics, camera noise and welding disturbances. Read from YAML
// (docs/simulator.md); every value is checked at load time with its position.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "seamtrack/geometry/sensor_settings.hpp"
#include "seamtrack/geometry/types.hpp"

namespace seamtrack::sim {

enum class JointType { v_groove, butt, lap, fillet, multi_pass, flat, step, bevel, u_groove, outside_corner };
inline constexpr JointType kJointTypes[] = {
    JointType::v_groove, JointType::u_groove,       JointType::bevel,      JointType::butt, JointType::fillet,
    JointType::lap,      JointType::outside_corner, JointType::multi_pass, JointType::flat, JointType::step};

enum class Side { left, right };
enum class LapEdge { square, rounded, sheared };

// Cross-section parameters, mm and radians. Which ones apply depends on the type.
struct JointSpec {
  JointType type = JointType::v_groove;
  double included_angle = 1.0471975511965976;  // v_groove, multi_pass, fillet, outside_corner (60 deg)
  double depth = 8.0;                          // groove depth (v_groove, multi_pass, bevel, u_groove)
  double root_gap = 0.0;                       // v_groove, multi_pass, bevel, u_groove; fillet: web off the flange
  double root_face = 0.0;                      // v_groove, multi_pass, bevel, u_groove
  double bevel_angle = 0.7853981633974483;     // bevel: the bevelled wall from the vertical (45 deg)
  Side square_side = Side::right;              // bevel: the plate with the square edge
  double root_radius = 4.0;                    // u_groove: radius of the rounded root
  double wall_angle = 0.17453292519943295;     // u_groove: walls above the root from the vertical (10 deg)
  double seam_line_width = 0.3;                // butt, closed (gap 0): the dark line's width
  double seam_line_albedo = 0.12;              // and its reflectance
  bool backing = false;                        // butt: a backing surface at the plate thickness, lit through the gap
  Side web_side = Side::left;                  // fillet: the standing plate
  double rotation = 0;                         // fillet, outside_corner: the joint turned in the cross-section (+: ccw)
  Side upper_side = Side::left;                // lap: the upper plate
  LapEdge edge = LapEdge::square;              // lap: the upper plate's edge
  double edge_radius = 1.0;                    // lap, rounded: the top corner's radius
  double edge_angle = 0.2617993877991494;      // lap, sheared: the edge face from the vertical, top set back (15 deg)
  double gap = 2.0;                            // butt
  double thickness = 10.0;                     // butt plates, lap upper plate
  double height = 10.0;                        // step block
  double width = 20.0;                         // step block
  double mismatch = 0.0;                       // right plate lower than the left one
  double half_width = 60.0;                    // plate extent either side of the seam
  int bead_count = 1;                          // multi_pass: beads side by side in the top layer
  double bead_fill = 3.0;                      // multi_pass: weld metal height above the root
  double bead_crown = 0.8;                     // multi_pass: convexity of each bead
  double gap_rate = 0.0;                       // d(gap)/ds, mm per mm (butt gap or root gap)
  double mismatch_rate = 0.0;                  // d(mismatch)/ds
};

// The seam path in the world: line and arc segments joined with continuous tangent,
// rising linearly and twisting slowly about its tangent.
struct PathSegment {
  double length = 0;     // arc length, mm
  double curvature = 0;  // 1/radius, + turns left (0: straight)
};

struct PathSpec {
  geometry::Vec3 start = geometry::Vec3::Zero();
  double heading = 0;  // rad, from world x towards y
  std::vector<PathSegment> segments{{400.0, 0.0}};
  double rise = 0;        // dz/ds (height change)
  double twist_rate = 0;  // rad per mm about the tangent
};

enum class TaughtPath { follow, straight };

struct MotionSpec {
  double speed = 10.0;                                 // mm/s along the path
  double fps = 25.0;                                   // frames per second
  double start = 20.0;                                 // arc length of the stripe at t = 0, mm
  geometry::Vec3 offset = geometry::Vec3::Zero();      // sensor offset in the seam frame [along, left, up], mm
  geometry::Vec3 offset_rpy = geometry::Vec3::Zero();  // rad, about the seam frame axes
  double lateral_rate = 0;  // mm/s drift to the left (a taught path that wanders off the seam)
  TaughtPath taught = TaughtPath::follow;
};

// The laser stripe and the camera.
struct OpticsSpec {
  double fwhm_px = 3.0;                   // stripe width at focus
  double skew = 1.0;                      // far-side / near-side width (1: symmetric Gaussian)
  double peak = 200.0;                    // grey level at normal incidence, nominal distance, reflectance 1
  double defocus_px_per_mm = 0;           // extra blur sigma per mm away from the focus distance
  double blur_px = 0;                     // camera blur sigma (adds in quadrature to every drawn width)
  double gain = 1.0;                      // camera gain on all collected light (before noise and clipping)
  double focus_offset = 0;                // mm beyond the nominal stripe distance that is in focus
  double speckle = 0;                     // multiplicative speckle contrast (std/mean)
  double background = 0;                  // grey level
  double gradient_u = 0, gradient_v = 0;  // grey levels per pixel
  double shot_noise = 0;                  // std^2 per grey level of signal (Poisson-like)
  double read_noise = 0;                  // std, grey levels
  double black_level = 0;                 // subtracted before clipping at 0 (black-clipped sensors)
  double ghost_ratio = 0;                 // optical ghost stripe: fraction of the main stripe
  double ghost_offset_px = 16.5;          // and its offset along v
  geometry::Vec3 laser_origin_c = geometry::Vec3::Zero();  // laser source, camera frame (0: default)
  bool laser_origin_set = false;
};

struct ArcSpec {
  bool enabled = false;
  double behind = 25.0;       // mm behind the stripe along the seam
  double lateral = 0;         // mm to the right of the root (beside the seam)
  double intensity = 400.0;   // grey levels at the core (saturates)
  double radius = 2.0;        // core radius, mm
  double halo_radius = 12.0;  // halo radius, mm
  double halo_intensity = 60.0;
  double flicker = 0.3;  // relative frame-to-frame variation
};

struct SpatterSpec {
  bool enabled = false;
  int count = 12;           // mean streaks per frame
  double length_px = 18.0;  // mean streak length
  double intensity = 300.0;
};

struct SmokeSpec {
  bool enabled = false;
  double density = 0.3;  // stripe attenuation 0..1
  double veil = 40.0;    // added grey level at full density
};

struct ReflectionSpec {
  bool enabled = false;
  double ratio = 0.25;  // reflected stripe brightness / direct
};

// Stretches of the stripe missing (absorbing scale, a shadowed or wet patch): per frame,
// `count` stretches at random columns, each about length_px long, the stripe dimmed to `residual`.
inline constexpr int kMaxDropouts = 8;
struct DropoutSpec {
  bool enabled = false;
  int count = 2;
  double length_px = 30;
  double residual = 0.05;
};

struct DirtPatch {
  double s0 = 0, s1 = 0;  // arc length range, mm
  double y0 = 0, y1 = 0;  // cross-section range (y to the right), mm
  double reflectance = 0.05;
};

struct DirtSpec {
  bool enabled = false;
  double patches_per_m = 10;               // random patches along the seam (from the scene seed)
  double length_min = 3, length_max = 10;  // mm along the seam
  double reflectance = 0.05;
  std::vector<DirtPatch> patches;  // explicit and generated
};

struct ScrapSpec {
  bool enabled = false;
  double at = 60;        // arc length where it starts, mm
  double length = 6;     // along the seam
  double width = 4;      // lateral
  double height = 3;     // above the surface it lies on
  double lateral = 0.5;  // centre offset from the seam, to the right
};

struct Disturbances {
  ArcSpec arc;
  SpatterSpec spatter;
  SmokeSpec smoke;
  ReflectionSpec reflection;
  DirtSpec dirt;
  ScrapSpec scrap;
  DropoutSpec dropout;
};

struct Scene {
  std::string source;  // file the scene came from
  std::string name;
  std::uint64_t seed = 1;
  geometry::SensorSettings sensor = geometry::chapter_sensor();
  JointSpec joint;
  PathSpec path;
  MotionSpec motion;
  OpticsSpec optics;
  Disturbances disturbances;
  int frames = 1;  // default sequence length for seam-render
  std::vector<std::string> notes;
};

// Throws ConfigError (file, line, column, key, value, reason) on any bad value.
Scene load_scene(const std::string& path);
Scene parse_scene(const std::string& yaml_text, const std::string& name);

std::string_view to_string(JointType type) noexcept;
std::string_view to_string(Side side) noexcept;
std::string_view to_string(LapEdge edge) noexcept;
// The catalogue family as the extractor spells it (`vision.joint`): u_groove is a
// v-groove, flat and step are "none".
std::string_view family(JointType type) noexcept;

}  // namespace seamtrack::sim
