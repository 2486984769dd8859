#include <gtest/gtest.h>

#include "chapter_sensor.hpp"
#include "seamtrack/geometry/jacobian.hpp"

using namespace seamtrack::geometry;

namespace {
Mat32 finite_difference(const SensorModel& s, const Vec2& uv, bool end_effector) {
  const double h = 1e-3;  // pixels; the triangulation is smooth, so O(h^2) ~ 1e-12 relative
  Mat32 j;
  for (int k = 0; k < 2; ++k) {
    Vec2 d = Vec2::Zero();
    d[k] = h;
    const auto f = [&](const Vec2& p) {
      return end_effector ? s.pixel_to_end_effector(p).point : s.pixel_to_camera(p).point;
    };
    j.col(k) = (f(uv + d) - f(uv - d)) / (2 * h);
  }
  return j;
}
}  // namespace

TEST(Jacobian, CameraFrameMatchesFiniteDifferencesOverTheImage) {
  const SensorModel s = seamtrack::testing::chapter_model();
  double worst = 0;
  for (double u = 0; u <= 767; u += 16)
    for (double v = 0; v <= 575; v += 16) {
      const Mat32 j = image_to_camera_jacobian(s.camera().intrinsics(), s.plane(), {u, v});
      const Mat32 fd = finite_difference(s, {u, v}, false);
      worst = std::max(worst, (j - fd).norm() / fd.norm());
    }
  EXPECT_LT(worst, 1e-6);
}

TEST(Jacobian, EndEffectorFrameMatchesFiniteDifferencesOverTheImage) {
  const SensorModel s = seamtrack::testing::chapter_model();
  double worst = 0;
  for (double u = 0; u <= 767; u += 16)
    for (double v = 0; v <= 575; v += 16) {
      const Mat32 j = image_to_end_effector_jacobian(s, {u, v});
      const Mat32 fd = finite_difference(s, {u, v}, true);
      worst = std::max(worst, (j - fd).norm() / fd.norm());
    }
  EXPECT_LT(worst, 1e-6);
}

TEST(Jacobian, ProjectionJacobianInvertsJOnThePlane) {
  // d uv / d p_e composed with J is the identity on image space.
  const SensorModel s = seamtrack::testing::chapter_model();
  const Vec2 uv(500, 200);
  const Vec3 p = s.pixel_to_end_effector(uv).point;
  const Mat2 id = end_effector_to_image_jacobian(s, p) * image_to_end_effector_jacobian(s, uv);
  EXPECT_LT((id - Mat2::Identity()).norm(), 1e-9);
}
