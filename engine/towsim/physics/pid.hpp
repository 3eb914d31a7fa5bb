// One PID + feed-forward loop with conditional-integration anti-windup, shared by both autopilots:
//   u = ff + kp e + clamp(ki I, +-limit) - kd rate,   dI/dt = e unless the integral term is at its limit
//   and the error would push it further.
#pragma once
#include <algorithm>

#include "towsim/model/surface.hpp"

namespace towsim {

inline double pid_loop(const Pid& k, double error, double rate, double integral, double& d_integral) {
  const double i_term = k.ki * integral;
  const bool saturated = (i_term >= k.integrator_limit && error * k.ki > 0) ||
                         (i_term <= -k.integrator_limit && error * k.ki < 0);
  d_integral = saturated ? 0.0 : error;
  return k.feed_forward + k.kp * error + std::clamp(i_term, -k.integrator_limit, k.integrator_limit) - k.kd * rate;
}

}  // namespace towsim
