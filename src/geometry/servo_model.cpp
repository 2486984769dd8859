#include "seamtrack/geometry/servo_model.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <cstdio>

namespace seamtrack::geometry {
namespace {

template <int N>
double min_sym_eigenvalue(const Eigen::Matrix<double, N, N>& m) noexcept {
  const Eigen::Matrix<double, N, N> s = 0.5 * (m + m.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(s, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

}  // namespace

EndEffectorPlane laser_plane_in_end_effector(const LaserPlane& plane, const Pose& e_T_c) noexcept {
  // n_e = eR_c [a b c]^T (a m + b n + c o with m n o the columns of eR_c); d_e = n_e . p.
  const Vec3 n_e = e_T_c.linear() * plane.normal();
  return {n_e.x(), n_e.y(), n_e.z(), n_e.dot(e_T_c.translation())};
}

std::optional<Mat3> seam_transfer_matrix(const EndEffectorPlane& plane, const Vec3& k, double eps) noexcept {
  const Vec3 n = plane.normal();
  const double d_e = n.dot(k);
  if (!std::isfinite(d_e) || std::abs(d_e) <= eps * n.norm() * k.norm()) return std::nullopt;
  return Mat3(Mat3::Identity() - k * n.transpose() / d_e);
}

StabilityReport check_stability(const Mat32& j_hat, const Mat23& m, const Mat3& f, const PidGains& g,
                                double t_r) noexcept {
  StabilityReport r;
  r.loop_gain = j_hat * m * f;
  // Orthonormal basis of range(J-hat): the subspace the image loop acts in.
  const Eigen::HouseholderQR<Mat32> qr(j_hat);
  const Mat32 q = qr.householderQ() * Mat32::Identity();
  r.reduced_loop_gain = q.transpose() * r.loop_gain * q;
  const Mat2 ki = q.transpose() * g.ki * q;
  const Mat2 kp_g = q.transpose() * g.kp * r.loop_gain * q;
  r.margin_ki_below_gain = min_sym_eigenvalue<2>(r.reduced_loop_gain - ki);
  r.margin_ki_below_kp_gain = min_sym_eigenvalue<2>(kp_g - Mat2::Identity() / t_r - ki);
  r.margin_kd = min_sym_eigenvalue<3>(t_r * Mat3::Identity() + t_r * g.kp - g.kd);
  r.loop_gain_positive_definite = min_sym_eigenvalue<2>(r.reduced_loop_gain) > 0;
  r.stable = t_r > 0 && std::isfinite(r.margin_ki_below_gain) && r.margin_ki_below_gain > 0 &&
             r.margin_ki_below_kp_gain > 0 && r.margin_kd > 0;
  return r;
}

std::string StabilityReport::explain() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Ki < G:                 margin %+.6f %s\n"
                "Ki < Kp G - I/Tr:       margin %+.6f %s\n"
                "Kd < Tr I + Tr Kp:      margin %+.6f %s\n"
                "G positive definite:    %s\n"
                "asymptotic stability:   %s",
                margin_ki_below_gain, margin_ki_below_gain > 0 ? "ok" : "VIOLATED", margin_ki_below_kp_gain,
                margin_ki_below_kp_gain > 0 ? "ok" : "VIOLATED", margin_kd, margin_kd > 0 ? "ok" : "VIOLATED",
                loop_gain_positive_definite ? "yes" : "no (stability not ensured, discussion (3))",
                stable ? "guaranteed by (49)" : "NOT guaranteed");
  return buf;
}

}  // namespace seamtrack::geometry
