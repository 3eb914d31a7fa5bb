// Parts shared by both vehicles: the second-order actuator, a lifting surface (wing, fin, plane, rudder)
// and one PID + feed-forward loop.
#pragma once
#include <Eigen/Core>
#include <string>

namespace towsim {

/// Second-order actuator: delta'' = wn^2 (delta_c - delta) - 2 zeta wn delta', with rate and deflection limits.
struct Actuator {
  double natural_frequency = 8.0;  ///< wn [rad/s]
  double damping = 0.8;            ///< zeta [-]
  double rate_limit = 0.5;         ///< [rad/s]
  double deflection_limit = 0.4;   ///< [rad]
};

/// A lifting surface (wing or fin) whose force comes from the local relative flow at its centre of pressure.
/// Positive deflection turns the lift along `normal_b` (lift direction at zero flow angle): alpha = alpha_flow + delta.
struct LiftingSurface {
  std::string name;
  Eigen::Vector3d position_b = Eigen::Vector3d::Zero();  ///< centre of pressure, body [m]
  Eigen::Vector3d normal_b = Eigen::Vector3d::UnitZ();   ///< unit lift direction at positive incidence, body
  Eigen::Vector3d span_b = Eigen::Vector3d::UnitY();     ///< unit span axis = x_b x normal_b
  double area = 0.0;               ///< planform [m^2]
  double aspect_ratio = 1.0;       ///< effective [-]
  double lift_slope = 2.5;         ///< dC_L/dalpha [1/rad]
  double crossflow_drag_coeff = 0.56;  ///< C_Dc for the alpha|alpha| term [-]
  double stall_angle = 0.3;        ///< [rad]
  double drag_coeff_zero = 0.01;   ///< C_D0 [-]
  double oswald = 0.8;             ///< span efficiency e in C_D = C_D0 + C_L^2/(pi e A) [-]
  Actuator actuator;
};

/// PID + feed-forward on one channel: u = ff + kp e + ki int(e) - kd d(y)/dt, clamped by the actuators.
struct Pid {
  double kp = 0.0, ki = 0.0, kd = 0.0;  ///< SI per channel [rad per unit of the measured quantity]
  double feed_forward = 0.0;            ///< [rad]
  double integrator_limit = 1.0;        ///< |ki * int(e)| bound (anti-windup) [rad]
};

}  // namespace towsim
