// The trim's warning for an autopilot loop whose integral cannot hold its trim command alone, shared by the
// towfish's and the tow vehicle's trims.
#pragma once
#include <cmath>
#include <string>

#include "towsim/physics/pid.hpp"
#include "towsim/trim/format.hpp"

namespace towsim {

/// Empty when the integral alone holds `command` [rad]. Otherwise why not, and `result` (what the steady
/// error leaves, e.g. "depth 99.82 m (set point 100.00)").
inline std::string hold_warning(const std::string& who, const char* loop, const Pid& k, double command,
                                const std::string& result) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  const LoopEquilibrium h = loop_hold(k, command);
  if (h.error == 0.0) return "";
  const double need = std::abs(command - k.feed_forward);
  const char* why = k.ki == 0.0                 ? "without integral (ki 0)"
                    : need > k.integrator_limit ? "beyond its integral limit"
                                                : "in its integral limit's rounded corner";
  return "the " + who + "'s " + loop + " loop holds its trim command of " + fmt(command * kDeg) + " deg " + why +
         ", with a steady error: " + result;
}

/// Appends the hold warning to `warning`, and to `shortfall` too when the loop has integral action and
/// misses by more than 1 cm of depth or 0.06 deg of pitch: then it was meant to reach its set point and
/// cannot (a loop without one leaves its steady error by design; within its limit's rounded corner the
/// error can be micrometres).
inline void add_hold_warning(std::string& warning, std::string& shortfall, const std::string& who, const char* loop,
                             const Pid& k, double command, const std::string& result) {
  const std::string w = hold_warning(who, loop, k, command, result);
  append_warning(warning, w);
  const double tolerance = std::string(loop) == "depth" ? 0.01 : 1e-3;  // [m] or [rad]
  if (k.ki != 0.0 && std::abs(loop_hold(k, command).error) > tolerance) append_warning(shortfall, w);
}

}  // namespace towsim
