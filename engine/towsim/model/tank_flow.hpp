// A ballast tank's water as a function of time. Its schedule's commands add up to a net rate that is
// constant between their starts and ends; the tank stops taking water when it is full and stops giving it
// when it is empty. So the water follows a known, piecewise-linear path, and the times where the tank fills
// or empties are known before the run: error-controlled steps end on them (run/breakpoints.hpp) as on the
// commands' own ends, and the tank reaches its capacity or empty without passing it.
#pragma once
#include <vector>

#include "towsim/model/vehicle.hpp"

namespace towsim {

/// The net flow of `tank` from its schedule and initial water: intervals of constant, nonzero rate, in
/// order, without overlap, each ending at a command's end or where the tank fills or empties.
std::vector<BallastTank::Flow> tank_flow(const BallastTank& tank);

/// The water [m^3] at time t that the tank's flow gives.
double tank_water(const BallastTank& tank, double t);

}  // namespace towsim
