// Loads on an axisymmetric hull (towfish and tow vehicle alike), about the body origin in body axes, from
// the velocity through the water nu_r = (u, v, w, p, q, r):
//   axial drag   X = -1/2 rho C_D A_f u|u|
//   cross-flow   per strip dx at x: -1/2 rho C_dc 2R(x) dx U_cf (v + x r, w - x q), U_cf = |(v + x r, w - x q)|
//                (Allen & Perkins), with its moments about the origin
//   body lift    -1/2 rho C_L A_f |u| (v + x_l r, w - x_l q) at x_l (viscous lift of the afterbody)
//   roll damping K = -K_pp p|p|
// The ideal-flow part (added mass, Munk moment) comes from the added-mass matrix (rigid_body.hpp).
#pragma once
#include "towsim/model/vehicle.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

Vec6 hull_loads(const Hull& h, double rho, const Vec6& nu_r);

/// Fills the strips of h: elliptic nose of length `nose`, parallel middle body, conical tail of length
/// `tail` to diameter `tail_d`, the nose tip at h.nose_x.
void make_hull_strips(Hull& h, double nose, double tail, double tail_d, int strips = 32);

/// Strip-theory added mass of the hull about the origin (m_a(x) = rho pi R^2 in sway and heave, with the
/// x-moments that couple them to yaw and pitch), plus Lamb's k1 surge term for the prolate spheroid of the
/// same length and volume. Positive-definite convention (M_A = -[X_udot ...]).
Mat6 hull_added_mass(const Hull& h, double rho, double volume);

/// Displaced volume of the strips [m^3] and its centroid x [m].
double hull_volume(const Hull& h, double* centroid_x = nullptr);

}  // namespace towsim
