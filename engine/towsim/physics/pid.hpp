// One PID + feed-forward loop with back-calculation anti-windup, shared by both autopilots:
//   u = ff + kp e + clamp(ki I, +-limit) - kd rate,   dI/dt = e - (ki I - clamp(ki I, +-limit)) / (ki T_t).
// Beyond its limit the integral is pulled back with the tracking time T_t (Astrom & Hagglund, PID
// Controllers, 1995, sec. 3.5), so a steady error holds it at ki I = limit + e ki T_t and the output at the
// limit. Unlike conditional integration (dI/dt = 0 at the limit while the error pushes outward), dI/dt is
// continuous in the state: an implicit step's Newton iteration and error estimate see no jump where a
// loop sits at its limit in steady flight (the RMV's depth loop in the calibrated trials cases).
#pragma once
#include <algorithm>

#include "towsim/model/surface.hpp"

namespace towsim {

constexpr double kAntiWindupTracking = 1.0;  ///< T_t [s]

/// dI/dt of an integral of gain ki whose term `demand` is clamped to `held`: the error, less the
/// back-calculation of what the clamp cuts off (the rpm governor's rack uses it too).
inline double back_calculated_rate(double error, double demand, double held, double ki) {
  return ki == 0.0 ? error : error - (demand - held) / (ki * kAntiWindupTracking);
}

/// The integral term within the loop's limit.
inline double held_term(const Pid& k, double term) { return std::clamp(term, -k.integrator_limit, k.integrator_limit); }

inline double pid_loop(const Pid& k, double error, double rate, double integral, double& d_integral) {
  const double i_term = k.ki * integral;
  const double held = held_term(k, i_term);
  d_integral = back_calculated_rate(error, i_term, held, k.ki);
  return k.feed_forward + k.kp * error + held - k.kd * rate;
}

/// The integral at which the loop is in equilibrium (dI/dt = 0) with its integral term giving `need`
/// (command - feed-forward) as far as its limit allows, and the steady error `error` making up the rest.
inline double steady_integral(const Pid& k, double need, double error) {
  if (k.ki == 0.0) return 0.0;
  return held_term(k, need) / k.ki + error * kAntiWindupTracking;
}

}  // namespace towsim
