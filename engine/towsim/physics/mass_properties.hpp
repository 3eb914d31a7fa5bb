// Mass properties of the tow vehicle from its fixed mass, the water in its ballast tanks and the contents
// of its fuel bags, recomputed at every evaluation: mass, CG and inertia (tank and bag contents as point
// masses at their centroids, parallel-axis terms included), and the rigid-body mass matrix about the origin.
//
// Momentum convention for water that floods a tank (or replaces burnt fuel): it enters with the vehicle's
// own velocity at the tank, so it brings no momentum relative to the body and M nudot = tau holds with the
// current M (no jet force). Venting likewise leaves with the body's velocity.
#pragma once
#include "towsim/model/vehicle.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

struct MassProperties {
  double mass = 0.0;                                      ///< [kg]
  Eigen::Vector3d cg_b = Eigen::Vector3d::Zero();          ///< [m]
  Eigen::Matrix3d inertia_cg = Eigen::Matrix3d::Zero();    ///< [kg m^2]
  Mat6 M_rb = Mat6::Zero();                               ///< about the origin
  double fuel_mass = 0.0;                                 ///< [kg]
};

/// tanks: water volume per tank [m^3]; fuel_fill in [0, 1].
MassProperties vehicle_mass_properties(const Vehicle& v, double rho, const double* tanks, double fuel_fill);

}  // namespace towsim
