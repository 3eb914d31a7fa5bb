// The surface-piercing mast of a semi-submersible. Its axis runs from the foot (body (x, 0, foot_z)) along
// body -z; the immersed length is where that line crosses the free surface z_n = 0:
//   l = clamp(d_foot / cos(tilt), 0, height),  cos(tilt) = -(R e_up).z,  d_foot the foot's depth,
// so immersion follows depth, heel and trim exactly. On the immersed part, at its mid-length:
//   buoyancy     rho g A_s l, straight up (NED -z): heave stiffness rho g A_s / cos(tilt), and a heel or
//                trim moment from its lever arm
//   side force   -1/2 rho c l |u| (a_L u v_l + C_dc |v_l| v_l), v_l the local sideslip velocity (this is the
//                force from yaw rate in a turn: v_l includes r x), with its roll moment from the height arm
//   axial drag   -1/2 rho C_d t l u|u|
#pragma once
#include <Eigen/Core>

#include "towsim/model/vehicle.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

struct MastLoads {
  Vec6 tau = Vec6::Zero();  ///< about the body origin, body axes
  double immersion = 0.0;   ///< immersed length [m]
  double volume = 0.0;      ///< immersed volume [m^3]
};

/// Depth of the mast's top, the foot's depth less height x cos(tilt) (negative: above the surface) [m];
/// -infinity without a mast.
double mast_top_depth(const Mast& mast, const Eigen::Vector3d& r_o, const Eigen::Matrix3d& R_nb);

/// The immersed part's strip added mass, rho pi (c/2)^2 per length in sway on the mast's axis from the foot
/// up `immersed` metres, coupled to roll by -z and to yaw by x (exact integrals over the length). The
/// vehicle's mass matrix takes it at each evaluation's immersion (`Vehicle::mast_strips`).
Mat6 mast_added_mass(const Mast& mast, double rho, double immersed);

/// r_o: origin position NED; nu_r: velocity through the water (body axes).
MastLoads mast_loads(const Mast& mast, double rho, double g, bool fluid, const Eigen::Vector3d& r_o,
                     const Eigen::Matrix3d& R_nb, const Vec6& nu_r);

}  // namespace towsim
