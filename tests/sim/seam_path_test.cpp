#include <gtest/gtest.h>

#include "seamtrack/sim/seam_path.hpp"

using namespace seamtrack;
using geometry::Vec3;

TEST(SeamPath, ArcStaysOnItsCircleAndNearestInvertsIt) {
  sim::PathSpec spec;
  spec.segments = {{100, 0}, {M_PI / 2 * 250, 1.0 / 250}, {50, 0}};
  const sim::SeamPath path(spec);
  EXPECT_NEAR(path.length(), 150 + M_PI / 2 * 250, 1e-9);
  const Vec3 centre(100, 250, 0);
  for (double s = 100; s <= 100 + M_PI / 2 * 250; s += 17) {
    const auto f = path.frame(s);
    EXPECT_NEAR((f.origin - centre).norm(), 250, 1e-9) << s;
    EXPECT_NEAR(f.tangent.dot(f.origin - centre), 0, 1e-9);  // tangent to the circle
    EXPECT_NEAR(path.nearest(f.origin + 3 * f.up + 2 * f.left), s, 1e-6);
  }
  // Continuous tangent at the joints; the end is the quarter circle's end.
  EXPECT_LT((path.frame(100 - 1e-9).tangent - path.frame(100 + 1e-9).tangent).norm(), 1e-6);
  EXPECT_NEAR(path.frame(path.length()).origin.x(), 350, 1e-9);
  EXPECT_NEAR(path.frame(path.length()).origin.y(), 300, 1e-9);
}

TEST(SeamPath, RiseAndTwistKeepARightHandedFrame) {
  sim::PathSpec spec;
  spec.rise = 0.05;
  spec.twist_rate = 0.2 * M_PI / 180;  // 0.2 deg per mm
  const sim::SeamPath path(spec);
  const auto f = path.frame(100);
  EXPECT_NEAR(f.origin.z(), 5, 1e-12);
  EXPECT_NEAR(f.tangent.cross(f.left).dot(f.up), 1, 1e-12);
  // 20 deg of twist about the tangent: up tilts away from vertical by that much.
  EXPECT_NEAR(std::acos(f.up.dot(path.frame(0).up.normalized())), 20 * M_PI / 180, 1e-3);
}
