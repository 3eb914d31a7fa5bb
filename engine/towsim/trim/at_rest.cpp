#include "towsim/trim/at_rest.hpp"

#include <algorithm>
#include <limits>

#include "towsim/model/tank_flow.hpp"
#include "towsim/physics/mass_properties.hpp"
#include "towsim/trim/format.hpp"

namespace towsim {

AtRest at_rest(const Vehicle& v, double rho, const std::vector<double>& tanks, double fuel_fill, double load) {
  AtRest r;
  r.mass = vehicle_mass_properties(v, rho, tanks.data(), fuel_fill).mass + load;
  r.hull_buoyancy = rho * v.hull_volume;
  r.mast_height = v.mast.present ? v.mast.height : 0.0;
  const double mast_volume = v.mast.present ? v.mast.section_area * v.mast.height : 0.0;
  r.max_buoyancy = r.hull_buoyancy + rho * mast_volume;
  r.mast_immersion = v.mast.present ? (r.mass - r.hull_buoyancy) / (rho * v.mast.section_area)
                                    : std::numeric_limits<double>::quiet_NaN();
  return r;
}

std::vector<double> fullest_tanks(const Vehicle& v) {
  std::vector<double> out;
  for (const BallastTank& t : v.tanks) {
    // The water is linear over each interval of the flow the run follows (model/tank_flow.hpp), so its
    // most is at the start or at an interval's end.
    double most = t.initial;
    for (const BallastTank::Flow& f : t.flow) most = std::max(most, tank_water(t, f.end));
    out.push_back(most);
  }
  return out;
}

double hanging_tow(const Model& m) {
  // An anchored cable is not a tow that hangs from the vehicle.
  if (m.top.type != CableEnd::Type::vehicle || m.bottom.type == CableEnd::Type::anchor) return 0.0;
  double end = 0.0;  // the end body's weight in water [N]
  if (m.bottom.type == CableEnd::Type::towfish)
    end = m.env.g * (m.bottom.towfish.mass - m.env.rho * m.bottom.towfish.displaced_volume);
  else if (m.bottom.type == CableEnd::Type::sphere)
    end = m.bottom.sphere.wet_weight;
  // Docked, the towfish is carried, lighter than water or not; on a cable a light one takes off at most
  // the cable's weight.
  if (m.docked) return end / m.env.g;
  return std::max(0.0, m.cable.wet_weight_per_length * m.cable.scope() + end) / m.env.g;
}

AtRestReport at_rest_report(const Model& m) {
  const Vehicle& v = m.top.vehicle;
  std::vector<double> start;
  for (const BallastTank& t : v.tanks) start.push_back(t.initial);
  AtRestReport r;
  // A docked towfish is part of the vehicle, not a tow that could be recovered.
  const double carried = m.docked ? hanging_tow(m) : 0.0;
  r.tow = m.docked ? 0.0 : hanging_tow(m);
  r.start = at_rest(v, m.env.rho, start, v.fuel.initial_fill, carried);
  const std::vector<double> full = fullest_tanks(v);
  r.heaviest = at_rest(v, m.env.rho, full, 0.0, carried);
  for (std::size_t i = 0; i < full.size(); ++i) r.tanks_fill = r.tanks_fill || full[i] > start[i];
  r.with_tow = at_rest(v, m.env.rho, start, v.fuel.initial_fill, carried + r.tow);
  return r;
}

namespace {

// A mass in kg to the kg, or to 0.1 kg below 1 kg (so that a shortfall never prints as 0).
std::string kg(double v) { return fmt(v, std::abs(v) < 1.0 ? 1 : 0); }

std::string displaced(const AtRest& a) {
  return a.mast_height > 0.0 ? "the hull and the whole mast displace" : "the hull displaces";
}

std::string state_text(const AtRest& a) {
  if (a.sinks()) return "sinks (" + kg(-a.reserve()) + " kg more than " + displaced(a) + ")";
  if (a.mass < a.hull_buoyancy)
    return "the hull rises through the surface (" + kg(a.hull_buoyancy - a.mass) + " kg lighter than it displaces)";
  if (a.mast_height == 0.0) return "floats only with its hull awash (no mast)";
  return "mast immersed " + fmt(a.mast_immersion) + " m of " + fmt(a.mast_height) + " (reserve " + kg(a.reserve()) +
         " kg)";
}

}  // namespace

std::string AtRestReport::text() const {
  std::string s = "at rest (no way on): " + state_text(start);
  if (heaviest.mass > start.mass)
    s += "; with the fuel burnt" + std::string(tanks_fill ? " and the tanks at their fullest: " : ": ") +
         state_text(heaviest);
  if (tow > 0.0) s += "; with the tow hanging below (" + kg(tow) + " kg in water): " + state_text(with_tow);
  return s;
}

std::string AtRestReport::shortfall() const {
  if (start.sinks()) return kg(-start.reserve()) + " kg short";
  if (heaviest.sinks())
    return kg(-heaviest.reserve()) + " kg short once its fuel is burnt" +
           (tanks_fill ? " and its tanks are at their fullest" : "");
  return "";
}

std::string AtRestReport::warning() const {
  const std::string s = shortfall();
  if (s.empty()) return "";
  return "at rest the vehicle would sink even with its tow recovered: " + s + " of what " + displaced(start) +
         " (under way its planes and speed can still hold it up)";
}

}  // namespace towsim
