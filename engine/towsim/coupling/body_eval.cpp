#include "towsim/coupling/body_eval.hpp"

#include "towsim/physics/actuator.hpp"
#include "towsim/physics/towfish_control.hpp"
#include "towsim/physics/towfish_loads.hpp"
#include "towsim/physics/vehicle_loads.hpp"

namespace towsim {

namespace {

void surfaces_derivative(const std::vector<LiftingSurface>& surfaces, const BodySlots& slots,
                         const Eigen::Ref<const Eigen::VectorXd>& x, BodyOutputs& out,
                         Eigen::Ref<Eigen::VectorXd> xdot) {
  for (int i = 0; i < slots.surfaces; ++i) {
    const int o = slots.actuator(i);
    out.deflection[i] = surface_deflection(surfaces[i].actuator, x[o]);
    actuator_derivative(surfaces[i].actuator, out.command[i], x[o], x[o + 1], xdot[o], xdot[o + 1]);
  }
}

}  // namespace

void add_docked_towfish(const Model& m, EndState& es, BodyOutputs& fish) {
  const Towfish& f = m.bottom.towfish;
  // The towfish's tow point on the vehicle's, axes aligned: its origin at p in vehicle axes, and its body
  // velocity H nu with H = [I, -S(p); 0, I]. Loads and mass matrix carried over by H^T (exact, also for the
  // Coriolis terms: the Jacobi identity makes H^T C(M_f, H nu) H nu = C(H^T M_f H, nu) nu).
  const Eigen::Vector3d p = m.top.vehicle.tow_point_b - f.tow_point_b;
  Mat6 H = Mat6::Identity();
  H.topRightCorner<3, 3>() = -skew(p);
  std::fill(fish.deflection.begin(), fish.deflection.end(), 0.0);
  const Vec6 tau_f = towfish_loads(f, m.env, es.pose.R, H * es.pose.nu, fish.deflection.data());
  es.tau += H.transpose() * tau_f;
  es.M += H.transpose() * f.mass_total * H;
}

double tank_rate(const BallastTank& tank, double t, double volume) {
  double rate = 0.0;
  for (const BallastTank::Flow& f : tank.flow)
    if (t >= f.start && t < f.end) rate = f.rate;
  // The flow already stops where the tank fills or empties. This stops water that is past its bound
  // anyway (a state not started from the tank's own initial water) from going further; the slack keeps a
  // stage that reaches the bound at the flow's end, to rounding, from being cut a stage early.
  const double slack = 1e-9 * tank.capacity;
  if ((volume > tank.capacity + slack && rate > 0.0) || (volume < -slack && rate < 0.0)) return 0.0;
  return rate;
}

void towfish_eval(const Model& m, const Towfish& f, const BodySlots& slots,
                  const Eigen::Ref<const Eigen::VectorXd>& x, EndState& es, BodyOutputs& out,
                  Eigen::Ref<Eigen::VectorXd> xdot) {
  const BodyPose& p = es.pose;
  const ControlMeasurement meas = measure_towfish(f, p.r_o, p.R, p.nu, m.env.current_n);
  const ControlOutput u = towfish_control(f.control, meas, x.data() + slots.control);
  for (int i = 0; i < StateLayout::kTowfishControls; ++i) xdot[slots.control + i] = u.d_integral[i];
  out.command[0] = u.wing;
  for (int i = 0; i < f.fins(); ++i) out.command[i + 1] = f.fin_mixing.row(i).dot(u.channel);
  surfaces_derivative(f.surfaces, slots, x, out, xdot);
  es.M = f.mass_total;
  es.M_inv = &f.mass_total_inv;
  es.tau = towfish_loads(f, m.env, p.R, p.nu, out.deflection.data());
}

void vehicle_eval(const Model& m, const Vehicle& v, const BodySlots& slots, double t,
                  const Eigen::Ref<const Eigen::VectorXd>& x, EndState& es, BodyOutputs& out,
                  Eigen::Ref<Eigen::VectorXd> xdot) {
  const BodyPose& p = es.pose;
  const double* tanks = x.data() + slots.tanks;
  const double fill = x[slots.fuel];
  out.mass = vehicle_mass_properties(v, m.env.rho, tanks, fill);
  for (int i = 0; i < slots.tank_count; ++i) xdot[slots.tanks + i] = tank_rate(v.tanks[i], t, tanks[i]);

  const Vec6 nu_r = relative_velocity(m.env, p.R, p.nu);
  const VehicleMeasurement meas = measure_vehicle(p.r_o, p.R, p.nu, nu_r);
  out.control = vehicle_control(v, t, meas, x.data() + slots.control, x.data() + slots.guidance);
  for (int k = 0; k < kChannels; ++k) xdot[slots.control + k] = out.control.d_integral[k];
  xdot[slots.guidance] = out.control.d_guidance[0];
  xdot[slots.guidance + 1] = out.control.d_guidance[1];
  xdot[slots.guidance + 2] = 0.0;  // the active waypoint and the turn's end: advanced between steps (run loop)
  xdot[slots.guidance + 3] = 0.0;
  if (out.control.guidance.rudder_override) out.control.channel[kChYaw] = 0.0;
  for (int i = 0; i < slots.surfaces; ++i) {
    double c = 0.0;
    for (int k = 0; k < kChannels; ++k) c += v.allocation(i, k) * out.control.channel[k];
    out.command[i] = c;
  }
  if (out.control.guidance.rudder_override)
    for (int i : v.guidance.rudder_surfaces) out.command[i] = out.control.guidance.rudder;
  surfaces_derivative(v.surfaces, slots, x, out, xdot);

  out.propulsion = propulsion(v.propulsion, m.env.rho, x[slots.engine], x[slots.engine + 1], nu_r);
  xdot[slots.engine] = out.propulsion.d_shaft;
  xdot[slots.engine + 1] = out.propulsion.d_governor;
  const double burn = v.propulsion.specific_fuel_consumption * std::max(out.propulsion.engine_power, 0.0);
  xdot[slots.fuel] = (fill > 0.0 && v.fuel.volume > 0.0) ? -burn / (v.fuel.fuel_density * v.fuel.volume) : 0.0;

  const Vec6 thrust = m.env.fluid_loads ? out.propulsion.tau : Vec6::Zero();
  const VehicleLoads loads = vehicle_loads(v, m.env, out.mass, p.r_o, p.R, p.nu, out.deflection.data(), thrust);
  out.mast = loads.mast;
  es.M = out.mass.M_rb;
  if (m.env.fluid_loads) es.M += loads.added_mass;
  es.M *= v.inertia_scale;
  es.tau = loads.tau;
}

}  // namespace towsim
