// Tow-vehicle autopilot and guidance. PID + feed-forward on roll, pitch, depth and yaw (physics/pid.hpp);
// each channel's command is distributed to the surfaces by the allocation matrix (deflection per unit
// command), so whether a pair of planes moves as a locked set or differentially, and which planes carry
// roll, pitch and depth, is set in the configuration. Signs are physical: a positive command asks for a
// positive roll moment (starboard down), a nose-up moment, more downforce, a starboard yaw moment.
//
// Guidance (nav/guidance_law.hpp) gives the rate of the heading command psi_c, a state; the yaw loop's
// derivative acts on r - dpsi_c/dt. In rudder mode the rudders take the table's command instead.
#pragma once
#include <Eigen/Core>

#include "towsim/model/vehicle.hpp"
#include "towsim/nav/guidance_law.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

struct VehicleMeasurement {
  Eigen::Vector3d euler;      ///< roll, pitch, yaw [rad]
  double depth, depth_rate;   ///< origin [m], [m/s]
  Eigen::Vector3d rates;      ///< p, q, r [rad/s]
  double speed;               ///< through the water [m/s]
  Eigen::Vector2d position;   ///< origin, north and east [m]
};

struct VehicleCommand {
  double channel[kChannels];    ///< roll, pitch, depth, yaw commands [rad]
  double d_integral[kChannels];
  double d_guidance[2];         ///< d(psi_c)/dt, d(turned)/dt
  GuidanceOutput guidance;
};

VehicleMeasurement measure_vehicle(const Eigen::Vector3d& r_o, const Eigen::Matrix3d& R_nb, const Vec6& nu,
                                   const Vec6& nu_r);

/// integrals: kChannels; guidance: the guidance state (psi_c, turned, active waypoint).
VehicleCommand vehicle_control(const Vehicle& v, double t, const VehicleMeasurement& m, const double* integrals,
                               const double* guidance);

}  // namespace towsim
