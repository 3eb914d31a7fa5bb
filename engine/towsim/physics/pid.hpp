// One PID + feed-forward loop with back-calculation anti-windup, shared by both autopilots:
//   u = ff + kp e + sat(ki I) - kd rate,   dI/dt = e - (ki I - sat(ki I)) / (ki T_t),
// sat the limit's clamp with rounded corners (soft_limit below). Beyond its limit the integral is pulled
// back with the tracking time T_t (Astrom & Hagglund, PID Controllers, 1995, sec. 3.5), so a steady error
// holds it at ki I = limit + e ki T_t and the output at the limit. Unlike conditional integration (dI/dt = 0
// at the limit while the error pushes outward), dI/dt is continuous in the state, and with the rounded
// corners so are its derivatives: an implicit step's Newton iteration sees no jump of f where a loop sits
// at its limit in steady flight (the RMV's depth loop in the calibrated trials cases), nor of the Jacobian
// where a loop's integral passes through its limit in a turn.
#pragma once
#include <algorithm>
#include <cmath>
#include <utility>

#include "towsim/model/surface.hpp"

namespace towsim {

constexpr double kAntiWindupTracking = 1.0;  ///< T_t [s]

/// dI/dt of an integral of gain ki whose term `demand` is clamped to `held`: the error, less the
/// back-calculation of what the clamp cuts off (the rpm governor's rack uses it too). ki = 0 is a loop
/// without integral: its state stays where it started (the trim's 0), where it would otherwise grow
/// without bound under the loop's steady error and weigh in the step's error test for nothing.
inline double back_calculated_rate(double error, double demand, double held, double ki) {
  return ki == 0.0 ? 0.0 : error - (demand - held) / (ki * kAntiWindupTracking);
}

/// Half-width of a saturation's rounded corner, as a fraction of the limit.
constexpr double kSoftCorner = 0.05;

/// clamp(x, -limit, limit) with its corners rounded: x itself for |x| <= limit - w, the limit for
/// |x| >= limit + w, and between them the parabola that meets both with the same slope (w = kSoftCorner
/// limit; it stays within w / 4 of the clamp). Continuous with a continuous slope: a hard clamp's jump of
/// slope made esdirk3's Newton iteration converge linearly, or fail, at every step whose stages straddled
/// it (the coupled default: 6 Newton failures and 11 rejected steps in 300 s, 0 and 3 with the corners
/// rounded).
inline double soft_limit(double x, double limit) {
  const double w = kSoftCorner * limit, a = std::abs(x);
  if (!std::isfinite(limit) || a <= limit - w) return x;
  const double d = a - limit - w;
  return std::copysign(a >= limit + w ? limit : limit - d * d / (4.0 * w), x);
}

/// The x in [0, limit + w] with soft_limit(x, limit) = y, for 0 <= y <= limit (the corner's inverse).
inline double soft_limit_inverse(double y, double limit) {
  const double w = kSoftCorner * limit;
  if (y <= limit - w) return y;
  return limit + w - 2.0 * std::sqrt(w * std::max(0.0, limit - y));
}

/// The loop with its proportional and derivative gains scaled by `factor` (a gain schedule; the integral
/// and its limit unchanged).
inline Pid scheduled(const Pid& k, double factor) {
  Pid s = k;
  s.kp *= factor;
  s.kd *= factor;
  return s;
}

/// The integral term within the loop's limit.
inline double held_term(const Pid& k, double term) { return soft_limit(term, k.integrator_limit); }

inline double pid_loop(const Pid& k, double error, double rate, double integral, double& d_integral) {
  const double i_term = k.ki * integral;
  const double held = held_term(k, i_term);
  d_integral = back_calculated_rate(error, i_term, held, k.ki);
  return k.feed_forward + k.kp * error + held - k.kd * rate;
}

/// The loop's equilibrium (dI/dt = 0) with its output `need` above the feed-forward (command - ff):
/// need = kp e + sat(ki I) and e = (ki I - sat(ki I)) / (ki T_t). Within the limit, e = 0 and the integral
/// holds need; beyond it, the steady error e makes up what the integral cannot hold; in the rounded corner
/// between, a small e (kp e at most kSoftCorner limit more than the clamp's). kp = 0 (no error term): the
/// integral holds need as far as it can, with e = 0.
struct LoopEquilibrium {
  double integral = 0.0, error = 0.0;
};

inline LoopEquilibrium loop_equilibrium(const Pid& k, double need) {
  if (k.ki == 0.0) return {0.0, k.kp > 0.0 ? need / k.kp : 0.0};
  const double L = k.integrator_limit, a = std::abs(need);
  if (a <= (1.0 - kSoftCorner) * L) return {need / k.ki, 0.0};
  if (!(k.kp > 0.0)) return {std::copysign(soft_limit_inverse(std::min(a, L), L), need) / k.ki, 0.0};
  // g(s) = sat(s) + c (s - sat(s)), c = kp / (ki T_t), increasing in s, g(L - w) < a <= g(L + w + a / c).
  const double c = k.kp / (k.ki * kAntiWindupTracking);
  double lo = (1.0 - kSoftCorner) * L, hi = (1.0 + kSoftCorner) * L + a / c;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi), held = soft_limit(mid, L);
    (held + c * (mid - held) < a ? lo : hi) = mid;
  }
  const double s = 0.5 * (lo + hi), e = (s - soft_limit(s, L)) / (k.ki * kAntiWindupTracking);
  return {std::copysign(s, need) / k.ki, std::copysign(e, need)};
}

/// The loop's equilibrium holding `command` (feed-forward included) in steady flight.
inline LoopEquilibrium loop_hold(const Pid& k, double command) { return loop_equilibrium(k, command - k.feed_forward); }

/// Where the loop's measured quantity settles while it holds `command`: the set point, less the steady error.
inline double held_at(double setpoint, const Pid& k, double command) { return setpoint - loop_hold(k, command).error; }

/// The commands the loop can give in steady flight: all with a proportional term (a steady error makes up
/// any), otherwise the feed-forward plus what its integral holds (nothing without one) [rad].
inline std::pair<double, double> loop_range(const Pid& k) {
  if (k.kp > 0.0) return {-INFINITY, INFINITY};
  const double held = k.ki > 0.0 ? k.integrator_limit : 0.0;
  return {k.feed_forward - held, k.feed_forward + held};
}

}  // namespace towsim
