// Second-order, rate- and deflection-limited control-surface actuator, as derivatives only:
//   d(delta)/dt = clamp(rate, +-rate_limit), held at zero against a deflection stop;
//   d(rate)/dt  = wn^2 (clamp(cmd, +-limit) - delta) - 2 zeta wn rate, held at zero once the rate is at
//                 its limit and pushing past it.
#pragma once
#include <algorithm>

#include "towsim/model/model.hpp"

namespace towsim {

inline void actuator_derivative(const Actuator& a, double command, double delta, double rate, double& d_delta,
                                double& d_rate) {
  const double cmd = std::clamp(command, -a.deflection_limit, a.deflection_limit);
  d_delta = std::clamp(rate, -a.rate_limit, a.rate_limit);
  if ((delta >= a.deflection_limit && d_delta > 0.0) || (delta <= -a.deflection_limit && d_delta < 0.0)) d_delta = 0.0;
  const double wn = a.natural_frequency;
  d_rate = wn * wn * (cmd - delta) - 2.0 * a.damping * wn * rate;
  if ((rate >= a.rate_limit && d_rate > 0.0) || (rate <= -a.rate_limit && d_rate < 0.0)) d_rate = 0.0;
}

}  // namespace towsim
