#include "towsim/physics/mast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace towsim {

double mast_top_depth(const Mast& mast, const Eigen::Vector3d& r_o, const Eigen::Matrix3d& R_nb) {
  if (!mast.present) return -std::numeric_limits<double>::infinity();
  return (r_o + R_nb * Eigen::Vector3d(mast.x, 0.0, mast.foot_z - mast.height)).z();
}

Mat6 mast_added_mass(const Mast& m, double rho, double immersed) {
  Mat6 A = Mat6::Zero();
  if (!m.present || immersed <= 0.0) return A;
  constexpr double kPi = 3.14159265358979323846;
  const double per_length = rho * kPi * 0.25 * m.chord * m.chord;
  // z runs from the foot (foot_z) up to foot_z - l: the integrals of 1, z and z^2 over it.
  const double l = immersed, z0 = m.foot_z, z1 = m.foot_z - l;
  const double i0 = l, i1 = 0.5 * (z0 * z0 - z1 * z1), i2 = (z0 * z0 * z0 - z1 * z1 * z1) / 3.0;
  A(1, 1) = per_length * i0;
  A(1, 5) = A(5, 1) = per_length * m.x * i0;
  A(1, 3) = A(3, 1) = -per_length * i1;
  A(3, 3) = per_length * i2;
  A(5, 5) = per_length * m.x * m.x * i0;
  A(3, 5) = A(5, 3) = -per_length * m.x * i1;
  return A;
}

MastLoads mast_loads(const Mast& mast, double rho, double g, bool fluid, const Eigen::Vector3d& r_o,
                     const Eigen::Matrix3d& R_nb, const Vec6& nu_r) {
  MastLoads out;
  if (!mast.present) return out;
  const Eigen::Vector3d foot_b(mast.x, 0.0, mast.foot_z);
  const double d_foot = (r_o + R_nb * foot_b).z();
  const double up = -R_nb(2, 2);  // (R * (0, 0, -1)).z: -cos(tilt)
  const double cos_tilt = std::max(-up, 1e-3);
  out.immersion = std::clamp(d_foot / cos_tilt, 0.0, mast.height);
  if (out.immersion <= 0.0) return out;
  const double l = out.immersion;
  out.volume = mast.section_area * l;
  const Eigen::Vector3d centre_b(mast.x, 0.0, mast.foot_z - 0.5 * l);
  const Eigen::Vector3d up_b = -R_nb.transpose().col(2);  // NED -z in body axes
  Eigen::Vector3d F = rho * g * out.volume * up_b;
  if (fluid) {
    const Eigen::Vector3d u_loc = nu_r.head<3>() + nu_r.tail<3>().cross(centre_b);
    const double u = u_loc.x(), v = u_loc.y();
    const double k = 0.5 * rho * mast.chord * l;
    F.y() -= k * (mast.lift_slope * std::abs(u) * v + mast.crossflow_drag_coeff * std::abs(v) * v);
    // Streamline curvature in a turn (yaw rate r): dC_L = pi c r / (2 u), toward the turn's centre, so the
    // force is k * (pi c / 2) * u * r (u^2 * dC_L): +y in a turn to starboard.
    constexpr double kPi = 3.14159265358979323846;
    F.y() += mast.curvature_factor * k * 0.5 * kPi * mast.chord * u * nu_r(5);
    F.x() -= 0.5 * rho * mast.drag_coeff * mast.thickness * l * u * std::abs(u);
  }
  out.tau.head<3>() = F;
  out.tau.tail<3>() = centre_b.cross(F);
  return out;
}

}  // namespace towsim
