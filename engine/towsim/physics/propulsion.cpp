#include "towsim/physics/propulsion.hpp"

#include <algorithm>
#include <cmath>

#include "towsim/physics/pid.hpp"
#include "towsim/physics/wageningen_data.hpp"

namespace towsim {

bool power_limited(const Propulsion& p, double rack_demand, double engine_rpm) {
  return rack_demand >= 1.0 && engine_rpm < (1.0 - p.limited_tolerance) * p.rpm_setpoint;
}

namespace {
constexpr double kPi = 3.14159265358979323846;

double interp(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), v);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double s = (v - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + s * (y[i] - y[i - 1]);
}

double poly(const std::vector<double>& c, double J) {
  double v = 0.0;
  for (std::size_t k = c.size(); k-- > 0;) v = v * J + c[k];
  return v;
}
}  // namespace

double propeller_kt(const PropellerCurves& c, double J) {
  J = std::clamp(J, 0.0, c.j_max);
  return c.table_j.empty() ? poly(c.kt_poly, J) : interp(c.table_j, c.table_kt, J);
}

double propeller_kq(const PropellerCurves& c, double J) {
  J = std::clamp(J, 0.0, c.j_max);
  return c.table_j.empty() ? poly(c.kq_poly, J) : interp(c.table_j, c.table_kq, J);
}

double engine_max_power(const Propulsion& p, double rpm) { return interp(p.power_rpm, p.power_max, rpm); }

void wageningen_b(int blades, double area_ratio, double pitch_ratio, PropellerCurves& c) {
  c.kt_poly.assign(4, 0.0);
  c.kq_poly.assign(4, 0.0);
  for (const WageningenTerm& t : kWageningenB) {
    const double v = t.c * std::pow(pitch_ratio, t.t) * std::pow(area_ratio, t.u) * std::pow(blades, t.v);
    (t.kt ? c.kt_poly : c.kq_poly)[t.s] += v;
  }
}

PropulsionOutput propulsion(const Propulsion& p, double rho, double n, double I, const Vec6& nu_r) {
  PropulsionOutput o;
  o.engine_rpm = 60.0 * p.gear_ratio * n;
  const double err = p.rpm_setpoint - o.engine_rpm;
  o.rack_demand = p.governor_kp * err + p.governor_ki * I;
  o.rack = std::clamp(o.rack_demand, 0.0, 1.0);
  // Back-calculation anti-windup (physics/pid.hpp): continuous where the rack sits at full power.
  o.d_governor = back_calculated_rate(err, o.rack_demand, o.rack, p.governor_ki);
  const double rpm_q = std::max(o.engine_rpm, p.power_rpm.front());
  const double q_max = engine_max_power(p, rpm_q) / (2.0 * kPi * rpm_q / 60.0);
  o.engine_torque = o.rack * q_max;
  o.engine_power = o.engine_torque * 2.0 * kPi * o.engine_rpm / 60.0;
  o.limited = power_limited(p, o.rack_demand, o.engine_rpm);

  const Eigen::Vector3d u_loc = nu_r.head<3>() + nu_r.tail<3>().cross(p.position_b);
  const double va = u_loc.x() * (1.0 - p.wake_fraction);
  const double ns = std::max(n, 1e-6), D = p.diameter;
  o.advance_ratio = va / (ns * D);
  const double kt = propeller_kt(p.curves, o.advance_ratio), kq = propeller_kq(p.curves, o.advance_ratio);
  o.thrust = p.rotors * kt * rho * n * std::abs(n) * D * D * D * D;
  o.prop_torque = p.rotors * kq * rho * n * std::abs(n) * D * D * D * D * D;
  o.d_shaft = (p.efficiency * p.gear_ratio * o.engine_torque - o.prop_torque) / (2.0 * kPi * p.shaft_inertia);
  const double cross2 = u_loc.y() * u_loc.y() + u_loc.z() * u_loc.z(), speed2 = cross2 + u_loc.x() * u_loc.x();
  const double sin2_beta = speed2 > 1e-12 ? cross2 / speed2 : 0.0;
  o.effective_thrust = (1.0 - p.thrust_deduction) * o.thrust * std::max(0.0, 1.0 - p.crossflow_loss * sin2_beta);
  o.tau.head<3>() = Eigen::Vector3d(o.effective_thrust, 0.0, 0.0);
  o.tau.tail<3>() = p.position_b.cross(o.tau.head<3>());
  if (!p.contra_rotating) o.tau[3] -= o.prop_torque;  // the engine's reaction on the hull
  return o;
}

}  // namespace towsim
