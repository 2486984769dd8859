#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "seamtrack/geometry/camera.hpp"

using namespace seamtrack::geometry;

TEST(Camera, IntrinsicMatrixIsEquationOne) {
  const Intrinsics k{2663.8, 2655.9, 445.7, 321.0};
  Mat3 expect;
  expect << 2663.8, 0, 445.7, 0, 2655.9, 321.0, 0, 0, 1;
  EXPECT_TRUE(k.matrix().isApprox(expect));
}

TEST(Camera, ProjectRejectsPointsBehind) {
  const Camera cam({1000, 1000, 320, 240});
  EXPECT_FALSE(cam.project({0, 0, 0}));
  EXPECT_FALSE(cam.project({1, 1, -5}));
  ASSERT_TRUE(cam.project({10, -5, 100}));
  EXPECT_NEAR(cam.project({10, -5, 100})->x(), 420, 1e-12);
  EXPECT_NEAR(cam.project({10, -5, 100})->y(), 190, 1e-12);
}

TEST(Camera, UndistortionInvertsDistortion) {
  const Camera cam({1200, 1190, 383.5, 287.5}, {-0.25, 0.12, 0.001, -0.0008, -0.02});
  for (double u = 0; u < 768; u += 37)
    for (double v = 0; v < 576; v += 29) {
      const auto n = cam.normalize({u, v});
      ASSERT_TRUE(n) << u << "," << v;
      const Vec2 back = cam.to_pixel(*n);
      EXPECT_NEAR(back.x(), u, 1e-7);
      EXPECT_NEAR(back.y(), v, 1e-7);
    }
}

TEST(Camera, UndistortionAgreesWithOpenCV) {
  const Intrinsics k{1200, 1190, 383.5, 287.5};
  const Distortion d{-0.25, 0.12, 0.001, -0.0008, -0.02};
  const Camera cam(k, d);
  cv::Mat K = (cv::Mat_<double>(3, 3) << k.kx, 0, k.u0, 0, k.ky, k.v0, 0, 0, 1);
  cv::Mat D = (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
  std::vector<cv::Point2d> in{{10, 10}, {700, 20}, {383, 287}, {50, 560}, {760, 570}}, out;
  cv::undistortPoints(in, out, K, D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  for (std::size_t i = 0; i < in.size(); ++i) {
    const auto n = cam.normalize({in[i].x, in[i].y});
    ASSERT_TRUE(n);
    EXPECT_NEAR(n->x(), out[i].x, 1e-6);
    EXPECT_NEAR(n->y(), out[i].y, 1e-6);
  }
}

TEST(Camera, ZeroDistortionIsExactPinhole) {
  const Camera cam({2663.8, 2655.9, 445.7, 321.0});
  const auto n = cam.normalize({100.25, 500.5});
  ASSERT_TRUE(n);
  EXPECT_DOUBLE_EQ(n->x(), (100.25 - 445.7) / 2663.8);
  EXPECT_DOUBLE_EQ(n->y(), (500.5 - 321.0) / 2655.9);
}
