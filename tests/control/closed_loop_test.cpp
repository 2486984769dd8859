// The controller's figures in closed loop on rendered frames:
// the torch against the true seam after the approach, per seam shape, speed and
// disturbance; gains against (49); scrap on the seam; feature loss. Each test
// prints its row of docs/results/closed-loop.md's tables.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "closed_loop.hpp"
#include "seamtrack/calib/gain_check.hpp"
#include "seamtrack/sim/scene.hpp"

using namespace seamtrack;
using namespace seamtrack::test;
using control::ServoMode;
using geometry::Mat3;
using geometry::Vec3;

namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // 5-10x slower: the 3 mm/s curved welds are left to the normal build
#else
constexpr bool kSanitized = false;
#endif

// Torch travel: the approach (the torch reaches the first measured point 25 mm
// in, then settles), then the curves of weld_scene, which start 45 mm in.
double weld_length(SeamShape s) { return s == SeamShape::straight ? 70 : s == SeamShape::arc ? 105 : 125; }

WeldSpec spec(SeamShape shape, Noise noise, double speed, ServoMode mode = ServoMode::look_ahead) {
  WeldSpec w;
  w.scene = weld_scene(shape, noise);
  w.servo.mode = mode;
  w.servo.speed_mm_s = speed;
  w.weld_mm = weld_length(shape);
  return w;
}

void row(const char* what, const WeldResult& r) {
  std::printf("| %s | %.3f | %.3f | %d | %d | %d | %d |\n", what, r.rms_mm, r.max_mm, r.scored, r.gated, r.missing,
              r.limit_events);
}

struct Case {
  SeamShape shape;
  Noise noise;
  double speed;
};
std::string name(const testing::TestParamInfo<Case>& i) {
  const char* s[] = {"straight", "arc", "s_curve"};
  return std::string(s[int(i.param.shape)]) + (i.param.noise == Noise::clean ? "_clean_" : "_arc_noise_") +
         std::to_string(int(i.param.speed)) + "mm_s";
}

class LookAhead : public testing::TestWithParam<Case> {};

}  // namespace

// Taught path 4 mm off to the side and turned by 2 degrees (a displaced part),
// look-ahead mode, default gains and limits, one frame of latency.
TEST_P(LookAhead, TorchStaysOnTheSeam) {
  const Case c = GetParam();
  if (kSanitized && c.speed < 10 && c.shape != SeamShape::straight) GTEST_SKIP() << "slow under sanitizers";
  const WeldResult r = run_weld(spec(c.shape, c.noise, c.speed));
  const std::string what =
      std::string(to_string(c.shape)) + ", " + to_string(c.noise) + ", " + std::to_string(int(c.speed)) + " mm/s";
  row(what.c_str(), r);
  RecordProperty("torch_rms_mm", std::to_string(r.rms_mm));
  RecordProperty("torch_max_mm", std::to_string(r.max_mm));
  ASSERT_TRUE(r.finished) << r.summary();
  EXPECT_EQ(r.holds, 0) << r.summary();
  EXPECT_GT(r.scored, 25) << r.summary();
  EXPECT_GT(r.max_torch_offset_mm, 3.0) << "the weld did start off the seam";
  EXPECT_LE(r.rms_mm, 0.1) << r.summary();
  EXPECT_LE(r.max_mm, 0.3) << r.summary();
}

INSTANTIATE_TEST_SUITE_P(
    Figures, LookAhead,
    testing::Values(Case{SeamShape::straight, Noise::clean, 3}, Case{SeamShape::straight, Noise::clean, 20},
                    Case{SeamShape::straight, Noise::arc, 3}, Case{SeamShape::straight, Noise::arc, 20},
                    Case{SeamShape::arc, Noise::clean, 3}, Case{SeamShape::arc, Noise::clean, 20},
                    Case{SeamShape::arc, Noise::arc, 3}, Case{SeamShape::arc, Noise::arc, 20},
                    Case{SeamShape::s_curve, Noise::clean, 3}, Case{SeamShape::s_curve, Noise::clean, 20},
                    Case{SeamShape::s_curve, Noise::arc, 3}, Case{SeamShape::s_curve, Noise::arc, 20}),
    name);

// The chapter's image-space law holds the stripe point on the taught image
// point; the torch, 25 mm behind it and not turned, is then off the seam by the
// part's rotation (25 mm x sin 2° = 0.87 mm) and, on curves, by the chord.
TEST(ImageSpace, TorchIsOffByTheLookAheadGeometry) {
  WeldSpec w = spec(SeamShape::straight, Noise::clean, 20, ServoMode::image_space);
  // 4 mm at max_step_correction_mm (0.1 mm per frame) take 40 frames, 32 mm at 20 mm/s.
  w.approach_mm = 50, w.weld_mm = 85;
  const WeldResult straight = run_weld(w);
  row("image space, straight, yaw 2°, 20 mm/s", straight);
  ASSERT_TRUE(straight.finished) << straight.summary();
  EXPECT_NEAR(straight.rms_mm, 25 * std::sin(2 * M_PI / 180), 0.1) << straight.summary();

  w.yaw_deg = 0;  // only displaced: the chapter's law is enough on a straight seam
  const WeldResult no_yaw = run_weld(w);
  row("image space, straight, yaw 0, 20 mm/s", no_yaw);
  EXPECT_LE(no_yaw.max_mm, 0.3) << no_yaw.summary();
  EXPECT_LE(no_yaw.rms_mm, 0.1) << no_yaw.summary();

  for (SeamShape s : {SeamShape::arc, SeamShape::s_curve}) {
    const WeldResult curved = run_weld(spec(s, Noise::clean, 20, ServoMode::image_space));
    row((std::string("image space, ") + to_string(s) + ", 20 mm/s").c_str(), curved);
    ASSERT_TRUE(curved.finished) << curved.summary();
    EXPECT_GT(curved.max_mm, 2.0) << "the torch cuts the curve";
  }
}

// (49) against the sampled loop. Start 0.05 mm off (within every limit for a
// stable loop), limits set to hold: gains that satisfy (49) and the sampled
// loop's bound settle without a limit event and without ringing; gains that
// violate (49) (Ki > the loop gain) grow until the gate holds; and gains that
// satisfy (49) but not the sampled loop (Kp = 2.5 with a frame of latency: the
// continuous-time (49) has no upper bound on Kp) also end in a hold, never a runaway.
TEST(Gains, StabilityConditionsAgainstTheClosedLoop) {
  struct G {
    const char* what;
    double kp;
    Vec3 ki;
    bool expect_stable;
  };
  const G gains[] = {{"Kp 0.5, Ki (0.05, 0.01, 0.02) (chapter)", 0.5, {0.05, 0.01, 0.02}, true},
                     {"Kp 0.3, Ki 0.02", 0.3, {0.02, 0.02, 0.02}, true},
                     {"Kp 0.5, Ki 1.2 (violates Ki < G)", 0.5, {1.2, 1.2, 1.2}, false},
                     {"Kp 2.5, Ki 0.05 (satisfies (49))", 2.5, {0.05, 0.05, 0.05}, false}};
  const sim::Scene scene = weld_scene(SeamShape::straight, Noise::clean);
  for (const G& g : gains) {
    calib::GainCheckOptions o;
    o.gains.kp = g.kp * Mat3::Identity();
    o.gains.ki = g.ki.asDiagonal();
    o.t_r = 4;  // frames, as the main job's check
    const bool satisfies_49 = calib::check_gains(scene.sensor, o).stable;

    WeldSpec w = spec(SeamShape::straight, Noise::clean, 20, ServoMode::image_space);
    w.servo.gains.kp = o.gains.kp;
    w.servo.gains.ki = o.gains.ki;
    w.lateral_mm = 0.05, w.yaw_deg = 0;
    w.limits.action = control::LimitAction::hold;
    w.limits.max_step_correction_mm = 0.3;
    w.servo.max_correction_step_mm = 10;  // the servo does not clamp: the gate sees the growth
    w.approach_mm = 30;
    const WeldResult r = run_weld(w);
    // Ringing: the sent lateral corrections after the approach.
    double sum2 = 0;
    int n = 0;
    for (std::size_t i = 0; i < r.correction.size(); ++i)
      if (r.in_score[i]) sum2 += r.correction[i] * r.correction[i], ++n;
    const double ring = n ? std::sqrt(sum2 / n) : NAN;
    std::printf("| %s | %s | %s (frame %d) | %.3f | %.4f | %s |\n", g.what, satisfies_49 ? "yes" : "no",
                r.limit_hold ? "limit hold" : "tracks", r.first_hold_frame, r.max_torch_offset_mm, ring,
                r.limit_hold ? control::to_string(r.last_verdict) : "");
    if (g.expect_stable) {
      EXPECT_TRUE(satisfies_49) << g.what;
      EXPECT_FALSE(r.limit_hold) << g.what << ": " << r.summary();
      EXPECT_EQ(r.limit_events, 0) << g.what << ": " << r.summary();
      EXPECT_LE(r.max_mm, 0.3) << g.what;
      EXPECT_LT(ring, 0.01) << g.what << ": corrections ring";
    } else {
      EXPECT_TRUE(r.limit_hold) << g.what << ": " << r.summary();
      EXPECT_GT(r.first_hold_frame, 2) << g.what << ": the error grew first";
      EXPECT_LT(r.max_torch_offset_mm, 1.0) << g.what << ": held before it ran away";
    }
    if (g.kp > 2) {
      EXPECT_TRUE(satisfies_49) << "(49) accepts any large Kp";
    }
    if (g.ki.x() > 1) {
      EXPECT_FALSE(satisfies_49);
    }
  }
}

// A 6 x 4 x 3 mm piece of scrap on the seam (config/scenes/v_groove_scrap.yaml,
// moved to where the torch is scored): the vision refuses or gates the frames that see
// it and the torch does not jump.
TEST(Scrap, RejectedWithoutATorchJump) {
  for (double speed : {20.0, 3.0}) {
    if (kSanitized && speed < 10) continue;
    WeldSpec w = spec(SeamShape::straight, Noise::clean, speed);
    w.scene = sim::load_scene(std::string(SEAMTRACK_SOURCE_DIR) + "/config/scenes/v_groove_scrap.yaml");
    // Stripe at 30 + torch 25 behind: the torch is scored from s = 40 on and is
    // over the scrap at 75..81 (the stripe saw it 25 mm earlier, after the approach).
    w.scene.disturbances.scrap.at = 75;
    w.weld_mm = 85;
    const WeldResult r = run_weld(w);
    row((std::string("scrap on the seam, ") + std::to_string(int(speed)) + " mm/s").c_str(), r);
    // Vision refuses the frames that see the scrap (no confident seam point: missing), or
    // gates them; slow enough, the refusals outlast control.hold_after_missing and the
    // weld holds rather than follow the scrap.
    if (speed > 10) {
      ASSERT_TRUE(r.finished) << r.summary();
    } else if (!r.finished) {
      EXPECT_TRUE(r.feature_hold) << r.summary();
    }
    EXPECT_GT(r.gated + r.path_rejections + r.missing, 0) << "the scrap was seen and refused";
    std::printf("  gated by vision %d, refused by vision %d, refused by the path gate %d\n", r.gated, r.missing,
                r.path_rejections);
    EXPECT_LE(r.max_mm, 0.3) << r.summary();
    EXPECT_LE(r.max_jump_mm, 0.3) << r.summary();
  }
}

// The camera sees nothing for 15 frames mid-weld: hold after hold_after_missing
// frames, no torch jump; the operator resumes and the weld ends on the seam.
TEST(FeatureLoss, HoldsThenResumes) {
  WeldSpec w = spec(SeamShape::straight, Noise::clean, 20);
  w.blank_from = 60, w.blank_to = 75;
  w.resume_after = 20;
  w.weld_mm = 90;
  const WeldResult r = run_weld(w);
  row("feature lost 15 frames, resumed, 20 mm/s", r);
  ASSERT_TRUE(r.feature_hold) << r.summary();
  EXPECT_EQ(r.first_hold_frame, w.blank_from + w.hold_after_missing - 1);
  EXPECT_EQ(r.holds, 1);
  EXPECT_TRUE(r.finished) << r.summary();
  EXPECT_LE(r.max_mm, 0.3) << r.summary();
  EXPECT_LE(r.max_jump_mm, 0.3) << r.summary();
}
