#include "seamtrack/geometry/pose.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace seamtrack::geometry {

RotationCheck check_rotation(const Mat3& r) noexcept {
  return {(r.transpose() * r - Mat3::Identity()).cwiseAbs().maxCoeff(), r.determinant()};
}

Mat3 nearest_rotation(const Mat3& r) noexcept {
  Eigen::JacobiSVD<Mat3> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 s = Mat3::Identity();
  s(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * s * svd.matrixV().transpose();
}

Pose make_pose(const Mat3& r, const Vec3& t) noexcept {
  Pose p = Pose::Identity();
  p.linear() = r;
  p.translation() = t;
  return p;
}

Pose pose_from_xyz_rpy(const Vec3& xyz, const Vec3& rpy) noexcept {
  const Mat3 r = (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
                  Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
                     .toRotationMatrix();
  return make_pose(r, xyz);
}

Vec3 rpy_from_rotation(const Mat3& r) noexcept {
  // Inverse of Rz(yaw) Ry(pitch) Rx(roll).
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

}  // namespace seamtrack::geometry
