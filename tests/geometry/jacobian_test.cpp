#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "chapter_sensor.hpp"
#include "seamtrack/geometry/jacobian.hpp"

using namespace seamtrack::geometry;

namespace {
// Pixel grid over the whole image, both last rows and columns included.
std::vector<Vec2> image_grid() {
  std::vector<Vec2> g;
  for (double u = 0;; u = std::min(u + 16, 767.0)) {
    for (double v = 0;; v = std::min(v + 16, 575.0)) {
      g.emplace_back(u, v);
      if (v == 575) break;
    }
    if (u == 767) break;
  }
  return g;
}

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
  const auto grid = image_grid();
  for (const Vec2& uv : grid) {
    const Mat32 j = image_to_camera_jacobian(s.camera().intrinsics(), s.plane(), uv);
    const Mat32 fd = finite_difference(s, uv, false);
    worst = std::max(worst, (j - fd).norm() / fd.norm());
  }
  EXPECT_EQ(grid.size(), 49u * 37u);
  EXPECT_LT(worst, 1e-6);
  std::printf("camera-frame J vs central differences: worst relative error %.2e over %zu pixels\n", worst, grid.size());
}

TEST(Jacobian, EndEffectorFrameMatchesFiniteDifferencesOverTheImage) {
  const SensorModel s = seamtrack::testing::chapter_model();
  double worst = 0;
  for (const Vec2& uv : image_grid()) {
    const Mat32 j = image_to_end_effector_jacobian(s, uv);
    const Mat32 fd = finite_difference(s, uv, true);
    worst = std::max(worst, (j - fd).norm() / fd.norm());
  }
  EXPECT_LT(worst, 1e-6);
  std::printf("end-effector J vs central differences: worst relative error %.2e\n", worst);
}

TEST(Jacobian, ProjectionJacobianInvertsJOnThePlane) {
  // d uv / d p_e composed with J is the identity on image space.
  const SensorModel s = seamtrack::testing::chapter_model();
  const Vec2 uv(500, 200);
  const Vec3 p = s.pixel_to_end_effector(uv).point;
  const Mat2 id = end_effector_to_image_jacobian(s, p) * image_to_end_effector_jacobian(s, uv);
  EXPECT_LT((id - Mat2::Identity()).norm(), 1e-9);
}
