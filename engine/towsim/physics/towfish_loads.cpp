#include "towsim/physics/towfish_loads.hpp"

#include <cmath>

#include "towsim/physics/lifting_surface.hpp"

namespace towsim {

Vec6 towfish_loads(const Towfish& f, const Environment& env, const Eigen::Matrix3d& R_nb, const Vec6& nu,
                   const double* deflections) {
  Vec6 tau = Vec6::Zero();
  const Eigen::Vector3d omega = nu.tail<3>();

  // Hydrostatics: weight at the CG, buoyancy at the origin.
  const Eigen::Vector3d down_b = R_nb.transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d weight_b = f.mass * env.g * down_b;
  tau.head<3>() += weight_b - env.rho * env.g * f.displaced_volume * down_b;
  tau.tail<3>() += f.cg_b.cross(weight_b);

  // Rigid-body Coriolis and centripetal terms.
  tau -= coriolis_times_nu(f.mass_rb, nu);
  if (!env.fluid_loads) return tau;

  const Eigen::Vector3d vc_b = R_nb.transpose() * env.current_n;
  Vec6 nu_r = nu;
  nu_r.head<3>() -= vc_b;
  const double u = nu_r[0], v = nu_r[1], w = nu_r[2], p = nu_r[3], q = nu_r[4], r = nu_r[5];
  const double half_rho = 0.5 * env.rho;

  // Added-mass Coriolis (Munk moment) and the added-mass force of turning in a current.
  const Vec6 ma = f.added_mass;
  tau -= coriolis_times_nu(ma.asDiagonal().toDenseMatrix(), nu_r);
  tau.head<3>() -= ma.head<3>().cwiseProduct(omega.cross(vc_b));

  // Hull: axial drag, cross-flow drag by strips, viscous body lift, roll damping.
  const double a_front = 0.25 * 3.14159265358979323846 * f.diameter * f.diameter;
  tau[0] -= half_rho * f.axial_drag_coeff * a_front * u * std::abs(u);
  for (std::size_t i = 0; i < f.strip_x.size(); ++i) {
    const double x = f.strip_x[i];
    const double vl = v + x * r, wl = w - x * q;
    const double k = half_rho * f.hull_crossflow_drag_coeff * f.strip_weight_diameter[i] * std::hypot(vl, wl);
    tau[1] -= k * vl;
    tau[2] -= k * wl;
    tau[4] += x * k * wl;
    tau[5] -= x * k * vl;
  }
  {
    const double x = f.body_lift_x;
    const double k = half_rho * f.body_lift_coeff * a_front * std::abs(u);
    const double Y = -k * (v + x * r), Z = -k * (w - x * q);
    tau[1] += Y;
    tau[2] += Z;
    tau[4] -= x * Z;
    tau[5] += x * Y;
  }
  tau[3] -= f.roll_damping * p * std::abs(p);

  // Lifting surfaces, each in its own local flow.
  for (std::size_t s = 0; s < f.surfaces.size(); ++s) {
    const LiftingSurface& ls = f.surfaces[s];
    const Eigen::Vector3d u_loc = nu_r.head<3>() + omega.cross(ls.position_b);
    const Eigen::Vector3d F = surface_force(ls, deflections[s], u_loc, env.rho);
    tau.head<3>() += F;
    tau.tail<3>() += ls.position_b.cross(F);
  }
  return tau;
}

}  // namespace towsim
