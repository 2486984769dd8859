#include <gtest/gtest.h>

#include "seamtrack/geometry/pose.hpp"

using namespace seamtrack::geometry;

TEST(Pose, NearestRotationRepairsFourDecimalMatrix) {
  Mat3 r;  // the chapter's eMc rotation, printed to 4 decimals
  r << -0.1301, -0.6102, -0.7815, -0.0299, 0.7903, -0.6120, 0.9911, -0.0562, -0.1210;
  const RotationCheck before = check_rotation(r);
  EXPECT_GT(before.orthonormality_error, 1e-6);
  EXPECT_LT(before.orthonormality_error, 1e-3);
  const Mat3 fixed = nearest_rotation(r);
  EXPECT_LT(check_rotation(fixed).orthonormality_error, 1e-12);
  EXPECT_NEAR(fixed.determinant(), 1, 1e-12);
  EXPECT_LT((fixed - r).cwiseAbs().maxCoeff(), 5e-4);
}

TEST(Pose, RpyRoundTrip) {
  const Vec3 rpy(0.3, -0.7, 2.1);
  const Pose p = pose_from_xyz_rpy({1, 2, 3}, rpy);
  EXPECT_LT((rpy_from_rotation(p.linear()) - rpy).norm(), 1e-12);
  EXPECT_LT((p.translation() - Vec3(1, 2, 3)).norm(), 1e-15);
}
