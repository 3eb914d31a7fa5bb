#include "towsim/model/tank_flow.hpp"

#include <algorithm>

namespace towsim {

std::vector<BallastTank::Flow> tank_flow(const BallastTank& tank) {
  std::vector<double> times;
  for (const BallastTank::Command& c : tank.schedule) {
    times.push_back(c.start);
    times.push_back(c.start + c.duration);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::vector<BallastTank::Flow> flow;
  double water = tank.initial;
  for (std::size_t i = 0; i + 1 < times.size(); ++i) {
    const double a = times[i], b = times[i + 1];
    double rate = 0.0;
    for (const BallastTank::Command& c : tank.schedule)
      if (a >= c.start && a < c.start + c.duration) rate += c.rate;
    // What the tank can still take (flooding) or give (venting) over [a, b).
    const double room = rate > 0.0 ? tank.capacity - water : water;
    if (rate == 0.0 || room <= 0.0) continue;
    const double end = std::min(b, a + room / std::abs(rate));
    flow.push_back({a, end, rate});
    water = end < b ? (rate > 0.0 ? tank.capacity : 0.0) : std::clamp(water + rate * (b - a), 0.0, tank.capacity);
  }
  return flow;
}

double tank_water(const BallastTank& tank, double t) {
  double water = tank.initial;
  for (const BallastTank::Flow& f : tank.flow) {
    if (t <= f.start) break;
    water += f.rate * (std::min(t, f.end) - f.start);
  }
  return std::clamp(water, 0.0, tank.capacity);
}

}  // namespace towsim
