// Towfish autopilot: PID + feed-forward loops on depth (-> depressor wing), pitch, roll and sideslip
// (-> tail fins through the mixing matrix). Signs are physical: a positive pitch command asks for a
// nose-up moment, a positive wing command for more downforce. The integral of each error is a state
// (StateLayout::control); integration stops while the integral term is at its limit (anti-windup).
#pragma once
#include <Eigen/Core>

#include "towsim/model/model.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

struct ControlMeasurement {
  double depth, depth_rate;        ///< NED z of the origin [m], dz/dt [m/s]
  double roll, pitch, sideslip;    ///< [rad]
  Eigen::Vector3d rates;           ///< p, q, r [rad/s]
  double speed;                    ///< through the water [m/s]
};

struct ControlOutput {
  double wing;                     ///< wing command [rad]
  Eigen::Vector3d channel;         ///< roll, pitch, yaw commands [rad]
  double d_integral[4];            ///< derivatives of the depth, pitch, roll, yaw integrals
};

ControlMeasurement measure_towfish(const Towfish& f, const Eigen::Vector3d& r_n, const Eigen::Matrix3d& R_nb,
                                   const Vec6& nu, const Eigen::Vector3d& current_n);

ControlOutput towfish_control(const TowfishControl& c, const ControlMeasurement& m, const double* integrals);

/// The fin loops' gain factor at speed u through the water (TowfishControl::schedule_speed; 1 without one).
double fin_gain_factor(const TowfishControl& c, double u);

}  // namespace towsim
