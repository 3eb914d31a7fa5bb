// Propulsion of the tow vehicle: engine, rpm governor, shaft and open-water propellers.
//   engine rpm  N_e = 60 i n (n the propeller shaft speed [rev/s], i the gear ratio)
//   governor    rack = clamp(kp e + ki I, 0, 1), e = N_set - N_e; dI/dt = e - (demand - rack) / (ki T_t)
//               (back-calculation anti-windup, T_t of physics/pid.hpp)
//   engine      Q_e = rack Q_max(N_e), Q_max = P_max(N_e) / (2 pi N_e / 60) (table; constant torque below it)
//   propeller   J = V_a / (n D), V_a = u_p (1 - w); per rotor T = KT rho n^2 D^4, Q = KQ rho n^2 D^5
//   shaft       2 pi I dn/dt = eta i Q_e - Q_prop
//   thrust      X = (1 - t) T (1 - k_cf sin^2 beta), beta the drift angle of the flow at the propeller
// Power limited: the rack at 1 while the engine rpm is below (1 - tol) of its set point.
#pragma once
#include "towsim/model/vehicle.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

struct PropulsionOutput {
  double rack = 0.0, rack_demand = 0.0;  ///< clamped, unclamped [-]
  double engine_rpm = 0.0;               ///< [rpm]
  double engine_torque = 0.0;            ///< [N m]
  double engine_power = 0.0;             ///< brake power [W]
  double advance_ratio = 0.0;            ///< J [-]
  double thrust = 0.0;                   ///< open-water thrust of all rotors [N]
  double prop_torque = 0.0;              ///< absorbed torque of all rotors [N m]
  double effective_thrust = 0.0;         ///< after thrust deduction and cross-flow loss [N]
  double d_shaft = 0.0, d_governor = 0.0;  ///< dn/dt [rev/s^2], dI/dt [rpm]
  bool limited = false;
  Vec6 tau = Vec6::Zero();               ///< thrust (and roll reaction) about the origin, body axes
};

/// Power limited: the rack demanded at or beyond full power while the engine runs below (1 - tol) of its set
/// point. The one test of the run's channel, its events and the trim's flag.
bool power_limited(const Propulsion& p, double rack_demand, double engine_rpm);

double propeller_kt(const PropellerCurves& c, double J);
double propeller_kq(const PropellerCurves& c, double J);
/// Engine maximum power at an engine rpm [W] (linear in the table, clamped to its ends).
double engine_max_power(const Propulsion& p, double rpm);

/// n: propeller shaft speed [rev/s]; I: governor integral; nu_r: velocity through the water.
PropulsionOutput propulsion(const Propulsion& p, double rho, double n, double I, const Vec6& nu_r);

/// The Wageningen B-series polynomial coefficients (Oosterveld & van Oossanen 1975, Re = 2e6), collapsed
/// to powers of J at Z blades, area ratio AE/A0 and pitch ratio P/D.
void wageningen_b(int blades, double area_ratio, double pitch_ratio, PropellerCurves& c);

}  // namespace towsim
