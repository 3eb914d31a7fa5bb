#include "towsim/physics/towfish_loads.hpp"

#include <cmath>

#include "towsim/physics/hull_loads.hpp"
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

  // Added-mass Coriolis (Munk moment) and the added-mass force of turning in a current.
  tau -= coriolis_times_nu(f.added_mass, nu_r);
  tau -= f.added_mass.leftCols<3>() * omega.cross(vc_b);

  tau += hull_loads(f.hull, env.rho, nu_r);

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
