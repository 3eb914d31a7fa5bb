// Every load on the towfish except the cable, as a generalized force about the body origin (the centre of
// buoyancy), body axes. With nu_r = nu - (R^T v_c, 0) the velocity through the (uniform, steady) water:
//
//   tau = g(eta) + hull(nu_r) + sum_surfaces(nu_r, delta) - C_RB(nu) nu - C_A(nu_r) nu_r - M_A (omega x v_c_b, 0)
//
// g: weight at the CG and buoyancy at the origin. Hull: axial drag -1/2 rho C_D A_f u|u|, Allen & Perkins
// cross-flow drag by strips -1/2 rho C_dc D(x) U_cf (v + x r, w - x q), a viscous body lift at body_lift_x,
// and roll damping. C_A holds the Munk moment. The last term is the added-mass force of turning in a current.
#pragma once
#include <Eigen/Core>

#include "towsim/model/model.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

/// deflections: one per surface (wing first). R_nb: body->NED. nu: body velocity (v, omega).
Vec6 towfish_loads(const Towfish& f, const Environment& env, const Eigen::Matrix3d& R_nb, const Vec6& nu,
                   const double* deflections);

}  // namespace towsim
