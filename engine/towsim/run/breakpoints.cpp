#include "towsim/run/breakpoints.hpp"

#include <algorithm>

namespace towsim {

std::vector<double> schedule_breakpoints(const Model& m) {
  std::vector<double> t;
  if (m.top.type == CableEnd::Type::vehicle) {
    const Vehicle& v = m.top.vehicle;
    for (const BallastTank& tank : v.tanks)
      for (const BallastTank::Flow& f : tank.flow) {
        t.push_back(f.start);
        t.push_back(f.end);
      }
    const Guidance& g = v.guidance;
    for (const HeadingStep& s : g.schedule) t.push_back(s.time);
    for (const RudderCommand& c : g.rudder) t.push_back(c.time);
    if (g.turn) t.push_back(g.turn_start);
  }
  if (m.top.type == CableEnd::Type::prescribed && m.tow.kind == TowPointMotion::Kind::turn) {
    const TowPointMotion& p = m.tow;
    t.push_back(p.turn_start);
    if (p.turn_angle > 0.0 && p.speed > 0.0) t.push_back(p.turn_start + p.turn_angle * p.turn_radius / p.speed);
  }
  std::erase_if(t, [&](double b) { return !(b > 0.0 && b < m.sim.duration); });
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

}  // namespace towsim
