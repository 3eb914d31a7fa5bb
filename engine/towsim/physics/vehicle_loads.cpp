#include "towsim/physics/vehicle_loads.hpp"

#include <algorithm>
#include <cmath>

#include "towsim/physics/hull_loads.hpp"
#include "towsim/physics/lifting_surface.hpp"

namespace towsim {

VehicleLoads vehicle_loads(const Vehicle& v, const Environment& env, const MassProperties& mp,
                           const Eigen::Vector3d& r_o, const Eigen::Matrix3d& R_nb, const Vec6& nu,
                           const double* deflections, const Vec6& thrust_tau) {
  VehicleLoads out;
  Vec6& tau = out.tau;
  const Eigen::Vector3d down_b = R_nb.transpose().col(2);
  const Eigen::Vector3d weight_b = mp.mass * env.g * down_b;
  tau.head<3>() += weight_b - env.rho * env.g * v.hull_volume * down_b;
  tau.tail<3>() += mp.cg_b.cross(weight_b);
  tau -= coriolis_times_nu(mp.M_rb, nu);

  const Vec6 nu_r = relative_velocity(env, R_nb, nu);
  out.mast = mast_loads(v.mast, env.rho, env.g, env.fluid_loads, r_o, R_nb, nu_r);
  tau += out.mast.tau;
  if (!env.fluid_loads) return out;

  out.added_mass = v.added_mass;
  if (v.mast_strips) out.added_mass += mast_added_mass(v.mast, env.rho, out.mast.immersion);
  const Eigen::Vector3d omega = nu.tail<3>(), vc_b = R_nb.transpose() * env.current_n;
  tau -= coriolis_times_nu(out.added_mass, nu_r);
  tau -= out.added_mass.leftCols<3>() * omega.cross(vc_b);
  tau += hull_loads(v.hull, env.rho, nu_r);

  // Near-surface wave-making drag, suction toward the surface and its pitch moment.
  const NearSurface& ns = v.near_surface;
  const double R = 0.5 * v.hull.diameter, L = v.hull.length, D = v.hull.diameter;
  const double decay = std::exp(-std::max(r_o.z() - R, 0.0) / ns.decay_length);
  const double u = nu_r[0], q = 0.5 * env.rho * u * u * decay;
  tau[0] -= ns.wave_drag_coeff * q * v.hull.frontal_area() * (u >= 0.0 ? 1.0 : -1.0);
  tau.head<3>() -= ns.suction_coeff * q * L * D * down_b;
  tau[4] += ns.pitch_moment_coeff * q * L * L * D;

  for (std::size_t s = 0; s < v.surfaces.size(); ++s) {
    const LiftingSurface& ls = v.surfaces[s];
    const Eigen::Vector3d u_loc = nu_r.head<3>() + nu_r.tail<3>().cross(ls.position_b);
    const Eigen::Vector3d F = surface_force(ls, deflections[s], u_loc, env.rho);
    tau.head<3>() += F;
    tau.tail<3>() += ls.position_b.cross(F);
  }
  tau += thrust_tau;
  return out;
}

}  // namespace towsim
