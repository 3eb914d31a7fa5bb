// Every load on the tow vehicle except the cable, as a generalized force about the body origin (the hull's
// centre of buoyancy), body axes, with nu_r = nu - (R^T v_c, 0):
//
//   tau = g(eta) - C_RB(nu) nu                         weight at the current CG, hull buoyancy at the origin
//       + mast(depth, heel, trim, nu_r)                 physics/mast.hpp
//       - C_A(nu_r) nu_r - M_A (omega x v_c_b, 0)       general added mass (Munk moment, couplings)
//       + hull(nu_r) + near_surface(depth, u)           physics/hull_loads.hpp; NearSurface
//       + sum_surfaces(nu_r, delta) + propulsion        planes and rudder in their local flow; thrust
#pragma once
#include <Eigen/Core>

#include "towsim/model/model.hpp"
#include "towsim/physics/mass_properties.hpp"
#include "towsim/physics/mast.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

struct VehicleLoads {
  Vec6 tau = Vec6::Zero();
  MastLoads mast;
  Mat6 added_mass = Mat6::Zero();  ///< the vehicle's, its mast's strips at this immersion included (fluid loads on)
};

/// deflections: one per surface; thrust_tau: from propulsion() (zero with fluid loads off).
VehicleLoads vehicle_loads(const Vehicle& v, const Environment& env, const MassProperties& mp,
                           const Eigen::Vector3d& r_o, const Eigen::Matrix3d& R_nb, const Vec6& nu,
                           const double* deflections, const Vec6& thrust_tau);

/// Velocity through the water in body axes.
inline Vec6 relative_velocity(const Environment& env, const Eigen::Matrix3d& R_nb, const Vec6& nu) {
  Vec6 nu_r = nu;
  nu_r.head<3>() -= R_nb.transpose() * env.current_n;
  return nu_r;
}

}  // namespace towsim
