// Times at which the equations jump or kink by schedule: a ballast tank's flow starts and stops (at its
// commands' ends, and where it fills or empties: model/tank_flow.hpp), a heading set point or a rudder
// command takes over, the guidance's turn starts, the prescribed tow point starts and ends its turn. An
// error-controlled step (dopri5, esdirk3) ends on each of them instead of straddling it: across a jump in f
// its error estimate is not the error (a tank flooding to full at 5 l/s ended 1.4e-4 m^3 past its 0.2 m^3
// under esdirk3 before steps stopped there). Fixed steps (rk4, ros2) are not affected.
#pragma once
#include <vector>

#include "towsim/model/model.hpp"

namespace towsim {

/// The schedule's breakpoints in (0, duration), sorted, each once.
std::vector<double> schedule_breakpoints(const Model& m);

}  // namespace towsim
