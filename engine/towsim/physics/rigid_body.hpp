// Rigid-body kinematics and the Coriolis-centripetal terms of Fossen's matrix form
// M nudot + C(nu) nu = tau, with nu = (v, omega) in body axes.
//
// For any symmetric 6x6 M (rigid body about the origin, or added mass), Fossen (2011, Thm 3.2) gives
//   C(nu) nu = [ omega x a1 ; v x a1 + omega x a2 ],  a1 = M11 v + M12 omega,  a2 = M21 v + M22 omega,
// which for the added mass includes the Munk moment of a body in ideal flow.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace towsim {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

/// C(nu) nu for a symmetric 6x6 mass matrix M.
inline Vec6 coriolis_times_nu(const Mat6& M, const Vec6& nu) {
  const Vec6 a = M * nu;
  Vec6 out;
  out.head<3>() = nu.tail<3>().cross(a.head<3>());
  out.tail<3>() = nu.head<3>().cross(a.head<3>()) + nu.tail<3>().cross(a.tail<3>());
  return out;
}

/// Rigid-body mass matrix about the body origin for mass m, CG at r_g and inertia about the CG.
inline Mat6 rigid_body_mass(double m, const Eigen::Vector3d& r_g, const Eigen::Matrix3d& inertia_cg) {
  Mat6 M = Mat6::Zero();
  const Eigen::Matrix3d S = skew(r_g);
  M.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  M.topRightCorner<3, 3>() = -m * S;
  M.bottomLeftCorner<3, 3>() = m * S;
  M.bottomRightCorner<3, 3>() = inertia_cg - m * S * S;
  return M;
}

/// Euler angles (roll, pitch, yaw) [rad], ZYX convention, of the body->NED rotation R.
inline Eigen::Vector3d euler_zyx(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

/// Quaternion (w, x, y, z) body->NED from Euler angles ZYX [rad].
inline Eigen::Quaterniond quat_from_euler(double roll, double pitch, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

}  // namespace towsim
