// Renders the laser stripe as the configured sensor sees it from an end-effector
// pose w_T_e, with exact ground truth. The stripe is the intersection of the laser
// plane with the workpiece, found analytically per cross-section sample (no ray
// marching), drawn as a Gaussian band only around that curve.
//
// Construction allocates every buffer; render() is noexcept and allocates nothing,
// so a closed-loop emulator can call it every servo cycle with any w_T_e.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "seamtrack/common/image.hpp"
#include "seamtrack/geometry/sensor_model.hpp"
#include "seamtrack/sim/profile.hpp"
#include "seamtrack/sim/scene.hpp"
#include "seamtrack/sim/seam_path.hpp"

namespace seamtrack::sim {

// A point known exactly: in pixels (OpenCV convention, distortion applied) and mm.
struct FeaturePoint {
  bool defined = false;    // the joint has this feature
  bool on_stripe = false;  // lit by the laser and seen by the camera (not hidden, not in a gap)
  bool in_image = false;
  geometry::Vec2 pixel = geometry::Vec2::Zero();
  geometry::Vec3 camera = geometry::Vec3::Zero();
  geometry::Vec3 end_effector = geometry::Vec3::Zero();
  geometry::Vec3 world = geometry::Vec3::Zero();
};

enum class RenderStatus {
  ok,
  no_seam_crossing,  // the laser plane does not cross the seam near the sensor
  bad_pose,          // non-finite or non-rigid w_T_e
  bad_image,         // the view does not match the sensor's image size
};
std::string_view to_string(RenderStatus s) noexcept;

struct GroundTruth {
  std::uint64_t frame = 0;
  double time = 0;    // s (render_at) or 0
  double seam_s = 0;  // arc length where the laser plane crosses the seam
  geometry::Pose w_T_e = geometry::Pose::Identity();
  std::array<FeaturePoint, kFeatureCount> features{};
  Feature seam_feature = Feature::root;
  FeaturePoint seam_point{};              // the point the tracker should follow
  JointType joint = JointType::v_groove;  // the scene's joint (family(joint): the catalogue family)
  // Measurement truth in the laser plane, mm (docs/simulator.md); NaN where undefined.
  double gap_mm = std::numeric_limits<double>::quiet_NaN();
  double width_mm = std::numeric_limits<double>::quiet_NaN();
  double mismatch_mm = std::numeric_limits<double>::quiet_NaN();
  double area_mm2 = std::numeric_limits<double>::quiet_NaN();
  // Per image column: v of the stripe centre (sub-pixel), NaN where the column has
  // no stripe. Where the stripe crosses a column more than once, the brightest crossing.
  std::vector<float> centre_v;
  std::vector<float> centre_intensity;  // its peak grey level before noise and clipping
  std::vector<std::uint8_t> crossings;  // how many times the stripe crosses the column
  // Every point the seam point is built from (Profile::defining) is lit and seen, none
  // is in a dropout nor drowned in arc glare: the joint can be located in this frame.
  bool joint_visible = false;
  float seam_glare = 0;  // arc glow + halo at the seam point's pixel, grey levels (before noise, clipping)
  bool arc_on = false;
  bool scrap_in_view = false;
  // Dropout stretches drawn in this frame, [u0, u1] px (features there are off the stripe).
  std::array<std::array<float, 2>, kMaxDropouts> dropouts{};
  std::size_t n_dropouts = 0;
};

class Renderer {
public:
  explicit Renderer(Scene scene);

  const Scene& scene() const noexcept { return scene_; }
  const geometry::SensorModel& sensor() const noexcept { return sensor_; }
  const SeamPath& path() const noexcept { return path_; }
  int width() const noexcept { return w_; }
  int height() const noexcept { return h_; }

  // A ground-truth record sized for this sensor (allocates; do it once).
  GroundTruth make_ground_truth() const;

  // The taught sensor pose at time t (scene motion) and at arc length s on the seam.
  geometry::Pose pose_at(double t) const noexcept;
  geometry::Pose pose_on_seam(double s) const noexcept;

  // Renders frame `frame` (seeds the frame's noise) seen from w_T_e.
  RenderStatus render(const geometry::Pose& w_T_e, std::uint64_t frame, common::MutableImageView out,
                      GroundTruth& gt) noexcept;
  // Renders frame index k of the scene's motion, at t = k / fps.
  RenderStatus render_frame(std::uint64_t k, common::MutableImageView out, GroundTruth& gt) noexcept;

private:
  struct Sample {
    geometry::Vec3 world;
    geometry::Vec2 pixel;
    geometry::Vec2 profile;  // (y, z) in the cross-section
    float intensity;         // grey levels, before noise
    float sigma;             // stripe sigma, px
    double s;
    std::uint16_t segment;
    bool ok;  // lit, visible and projected
  };
  struct Hit {  // where a profile point (y, z) meets the laser plane
    double s;
    geometry::Vec3 world;
    SeamFrame frame;  // the seam frame at s
  };

  bool locate(double y, double z, double s_guess, Hit& hit) const noexcept;
  bool far_outside(const geometry::Vec2& px) const noexcept;
  double find_crossing(double s_guess) const noexcept;
  FeaturePoint point_truth(const Profile& p, const geometry::Vec2& q) const noexcept;
  void fill_feature(const Profile& p, Feature f, FeaturePoint& fp) const noexcept;
  void joint_visibility(GroundTruth& gt) noexcept;
  float glare_at(const geometry::Vec2& px) const noexcept;
  void glare_truth(GroundTruth& gt) const noexcept;
  bool sees(const Profile& p, const Hit& hit, double y, double z, std::size_t seg, bool laser) const noexcept;
  void sample_profile(const Profile& p) noexcept;
  void add_reflections(const Profile& p) noexcept;
  void ground_truth_line(GroundTruth& gt) noexcept;
  void geometric_centre(GroundTruth& gt) const noexcept;
  void measurements(GroundTruth& gt) const noexcept;
  void draw_samples(std::span<const Sample> s, float scale, float dv) noexcept;
  void draw_run(std::span<const Sample> run, float scale, float dv, const double level[2]) noexcept;
  void draw_column_gauss(int u, double v, double sigma_near, double sigma_far, double peak, bool far_is_down) noexcept;
  void draw_row_gauss(int v, double u, double sigma_near, double sigma_far, double peak, bool far_is_right) noexcept;
  bool far_is_right(double du_dv) const noexcept;
  void draw_disc(const geometry::Vec2& c, double sigma, double peak) noexcept;
  void draw_disturbances(std::uint64_t seed, GroundTruth& gt) noexcept;
  void draw_dropouts(std::uint64_t seed, GroundTruth& gt) noexcept;
  void compose(std::uint64_t seed, common::MutableImageView out) noexcept;
  double dirt_factor(double s, double y) const noexcept;

  Scene scene_;
  geometry::SensorModel sensor_;
  SeamPath path_;
  int w_ = 0, h_ = 0;
  geometry::Pose e_T_seam_ = geometry::Pose::Identity();  // nominal seam frame seen by the sensor
  geometry::Vec3 laser_c_ = geometry::Vec3::Zero();       // laser source, camera frame
  double nominal_depth_ = 0;                              // camera z of the nominal seam point

  // Per-frame state (sized at construction).
  geometry::Pose w_T_c_ = geometry::Pose::Identity(), c_T_w_ = geometry::Pose::Identity();
  geometry::Vec3 plane_n_w_ = geometry::Vec3::Zero();  // laser plane n . p + plane_d_w_ = 0 (world)
  double plane_d_w_ = 0, plane_slope_ = 1;
  double seam_s_ = 0;
  // Image direction of "further from the sensor" at the nominal seam point: the laser
  // plane's down (-up) projected; the skewed tail lies on the side of the stripe it points to.
  geometry::Vec2 far_dir_{0, 1};
  bool far_is_down_ = true;
  Profile profile_{};
  std::array<geometry::Vec2, Profile::kMaxDefining> defining_px_{};  // the defining points in the image
  std::vector<Sample> samples_, reflected_;
  std::size_t n_samples_ = 0, n_reflected_ = 0;
  std::vector<float> light_;    // laser + emitted light, grey levels
  std::vector<float> clean_v_;  // per column: the clean geometric profile, for (32)
  std::uint32_t speckle_seed_ = 0;
  std::vector<float> glow_col_, glow_row_, halo_col_, halo_row_;
  std::vector<float> noise_;       // N(0,1) table, drawn from by per-row offsets
  std::vector<float> row_, ramp_;  // one row being composed; the background's u gradient
  // Multiplicative speckle of one pixel, fixed within a frame (so overlapping legs agree).
  float speckle_at(std::size_t idx) const noexcept {
    if (scene_.optics.speckle <= 0) return 1.0f;
    const std::uint32_t h = std::uint32_t(idx) * 0x9E3779B1u + speckle_seed_;
    return speckle_[(h ^ (h >> 15)) & (kSpeckleTable - 1)];
  }
  static constexpr std::size_t kSpeckleTable = std::size_t(1) << 16;
  std::vector<float> speckle_;
  float glow_a_ = 0, halo_a_ = 0, veil_ = 0;
};

}  // namespace seamtrack::sim
