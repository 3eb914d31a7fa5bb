// Second-order, rate- and deflection-limited control-surface actuator, as derivatives only. The state is
// the servo's position delta and rate; the surface sits at clamp(delta, +-limit), on its stop while the
// servo's overshoot carries delta past it:
//   d(delta)/dt = clamp(rate, +-rate_limit)
//   d(rate)/dt  = wn^2 (clamp(cmd, +-limit) - delta) - 2 zeta wn rate - 4 wn (rate - clamp(rate, +-rate_limit))
// The last term keeps the rate state within a small excess of its limit (anti-windup), continuously: every
// function of the state here is continuous, so an implicit stage never has to straddle a jump of f (a rate
// held at zero at a stop, or at the rate limit, made the error-controlled steps collapse wherever the
// surfaces saturated).
#pragma once
#include <algorithm>

#include "towsim/model/model.hpp"

namespace towsim {

inline double surface_deflection(const Actuator& a, double delta) {
  return std::clamp(delta, -a.deflection_limit, a.deflection_limit);
}

inline void actuator_derivative(const Actuator& a, double command, double delta, double rate, double& d_delta,
                                double& d_rate) {
  const double wn = a.natural_frequency;
  const double cmd = std::clamp(command, -a.deflection_limit, a.deflection_limit);
  d_delta = std::clamp(rate, -a.rate_limit, a.rate_limit);
  d_rate = wn * wn * (cmd - delta) - 2.0 * a.damping * wn * rate - 4.0 * wn * (rate - d_delta);
}

}  // namespace towsim
