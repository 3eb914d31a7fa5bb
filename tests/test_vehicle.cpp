// The tow vehicle (RMV) and the two general cable ends: propulsion against the open-water curves, the
// infinitely-heavy-vehicle limit, Newton's third law at both tow points, momentum conservation, the power
// limit, depth and pitch hold, anti-windup (continuous, and held by esdirk3 at the limits in a steady tow),
// mast heave stiffness, Kirchhoff's equations for a general added mass, and
// located config errors.
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "support.hpp"
#include "towsim/config/error.hpp"
#include "towsim/coupling/derivative.hpp"
#include "towsim/physics/mass_properties.hpp"
#include "towsim/physics/pid.hpp"
#include "towsim/physics/propulsion.hpp"
#include "towsim/physics/towfish_loads.hpp"
#include "towsim/physics/rigid_body.hpp"
#include "towsim/physics/vehicle_loads.hpp"
#include "towsim/physics/mast.hpp"
#include "towsim/model/tank_flow.hpp"
#include "towsim/run/breakpoints.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;

namespace {

// KT and KQ straight from the shipped CSV (an independent reading of the data file).
std::pair<double, double> kt_kq_from_csv(double J, double pd, double ae, double z) {
  std::ifstream in(std::string(TOWSIM_SOURCE_DIR) + "/data/wageningen-b-series.csv");
  std::string line;
  double kt = 0, kq = 0;
  while (std::getline(in, line)) {
    if (line.rfind("KT,", 0) != 0 && line.rfind("KQ,", 0) != 0) continue;
    std::stringstream ss(line.substr(3));
    double c, s, t, u, v;
    char comma;
    ss >> c >> comma >> s >> comma >> t >> comma >> u >> comma >> v;
    const double term = c * std::pow(J, s) * std::pow(pd, t) * std::pow(ae, u) * std::pow(z, v);
    (line[1] == 'T' ? kt : kq) += term;
  }
  return {kt, kq};
}

Model alone(const std::vector<std::string>& sets = {}) {
  std::vector<std::string> s = {"end_body=null", "cable=null", "towfish=null"};
  s.insert(s.end(), sets.begin(), sets.end());
  return load("default.yaml", s);
}

}  // namespace

TEST_CASE("propulsion: thrust and torque equal the Wageningen B4-70 curves at bollard and at speed", "[vehicle][propulsion]") {
  // The B4-70 at P/D 1.0, the published curve below (the calibration fits the pitch ratio and takes the
  // contra-rotating pair's blade area, 1.05: docs/calibration.md).
  const Model m = load("default.yaml", {"vehicle.propulsion.propeller.wageningen_b.pitch_ratio=1.0",
                                        "vehicle.propulsion.propeller.wageningen_b.area_ratio=0.70"});
  const Propulsion& p = m.top.vehicle.propulsion;
  const double rho = m.env.rho, n = 15.0, D = p.diameter;
  for (double u : {0.0, 3.0, 5.5}) {
    Vec6 nu_r = Vec6::Zero();
    nu_r[0] = u;
    const PropulsionOutput o = propulsion(p, rho, n, 0.0, nu_r);
    const double J = u * (1.0 - p.wake_fraction) / (n * D);
    const auto [kt, kq] = kt_kq_from_csv(J, 1.0, 0.70, 4.0);
    // The same polynomial summed two ways: agreement to rounding (1e-12 relative).
    CHECK(o.thrust == Approx(kt * rho * n * n * std::pow(D, 4)).epsilon(1e-12));
    CHECK(o.prop_torque == Approx(kq * rho * n * n * std::pow(D, 5)).epsilon(1e-12));
    CHECK(o.effective_thrust == Approx((1.0 - p.thrust_deduction) * o.thrust).epsilon(1e-12));
  }
  // Published B4-70, P/D 1.0 bollard values (Oosterveld & van Oossanen): KT(0) about 0.45, 10 KQ(0) about 0.63.
  const auto [kt0, kq0] = kt_kq_from_csv(0.0, 1.0, 0.70, 4.0);
  CHECK(kt0 == Approx(0.45).margin(0.03));
  CHECK(10 * kq0 == Approx(0.63).margin(0.05));
}

TEST_CASE("power limit: an rpm set point inside the power curve is reached, one beyond it is flagged", "[vehicle][propulsion]") {
  const SteadyState ok = trim(load("default.yaml"));
  REQUIRE(ok.vehicle.present);
  CHECK_FALSE(ok.vehicle.power_limited);
  CHECK(ok.vehicle.engine_rpm == Approx(2437.0).epsilon(1e-9));
  CHECK(ok.vehicle.rack < 1.0);
  const Model hi = load("default.yaml", {"vehicle.propulsion.governor.rpm_setpoint=3200", "simulation.duration_s=30",
                                         "vehicle.guidance.turn.start_s=25"});
  const SteadyState lim = trim(hi);
  CHECK(lim.vehicle.power_limited);
  CHECK(lim.vehicle.engine_rpm < 3200.0 * 0.99);
  CHECK(lim.vehicle.rack == Approx(1.0));
  // The engine delivers its table power at the achieved rpm (interpolated table, 1e-9).
  CHECK(lim.vehicle.power == Approx(engine_max_power(hi.top.vehicle.propulsion, lim.vehicle.engine_rpm)).epsilon(1e-9));
  const RunResult r = run_simulation(hi, lim.x);
  INFO(r.status.str());
  REQUIRE(r.status.code == RunStatus::Code::ok);
  for (double f : channel(r, "rmv_power_limited")) CHECK(f == 1.0);
  // Steady trim: the rpm stays where trim put it (0.5 rpm over 25 s of straight flight).
  const auto& rpm = channel(r, "rmv_engine_rpm");
  CHECK(std::abs(rpm[200] - lim.vehicle.engine_rpm) < 0.5);
}

TEST_CASE("power limit: a set point a few rpm beyond full power is limited in the trim, the run and its summary alike",
          "[vehicle][propulsion]") {
  // The run's test used to allow 0.5 % below the set point at full rack, the trim's none: a trim at 2593 of
  // 2600 rpm said POWER LIMITED, and its run recorded a power-limited fraction of 0.
  const double top = trim(load("default.yaml", {"vehicle.propulsion.governor.rpm_setpoint=3200"})).vehicle.engine_rpm;
  const std::string near = "vehicle.propulsion.governor.rpm_setpoint=" + std::to_string(top + 5.0);
  const std::vector<std::string> straight = {near, "simulation.duration_s=20", "vehicle.guidance.turn=null"};
  const Model m = load("default.yaml", straight);
  const SteadyState ss = trim(m);
  REQUIRE(ss.vehicle.engine_rpm == Approx(top).epsilon(1e-6));
  CHECK(ss.vehicle.power_limited);
  const RunResult r = run_simulation(m, ss.x);
  REQUIRE(r.status.code == RunStatus::Code::ok);
  for (double f : channel(r, "rmv_power_limited")) CHECK(f == 1.0);
  // A tolerance of 1 % judges both the same way: at the set point within it, so neither is limited.
  std::vector<std::string> tolerant = straight;
  tolerant.push_back("vehicle.propulsion.governor.limited_tolerance=0.01");
  const Model mt = load("default.yaml", tolerant);
  const SteadyState st = trim(mt);
  CHECK_FALSE(st.vehicle.power_limited);
  CHECK(st.warning.find("power limited") == std::string::npos);
  const RunResult rt = run_simulation(mt, st.x);
  REQUIRE(rt.status.code == RunStatus::Code::ok);
  for (double f : channel(rt, "rmv_power_limited")) CHECK(f == 0.0);
}

TEST_CASE("anti-windup: the integral's rate is continuous through its limit and zero at the loop's equilibrium", "[vehicle][control]") {
  // Back-calculation (physics/pid.hpp): with a steady error pushing outward, dI/dt changes by O(eps) across
  // ki I = limit, where conditional integration jumped from e to 0; at the loop's equilibrium it is zero.
  Pid k;
  k.kp = 0.15, k.ki = 0.03, k.kd = 0.3, k.integrator_limit = 0.04;
  const double e = 0.4, eps = 1e-9, at_limit = k.integrator_limit / k.ki;
  double below = 0.0, above = 0.0, steady = 0.0;
  const double u_below = pid_loop(k, e, 0.0, at_limit - eps, below);
  const double u_above = pid_loop(k, e, 0.0, at_limit + eps, above);
  CHECK(std::abs(above - below) < 1e-6 * e);
  CHECK(u_above == Approx(u_below).margin(1e-9));
  // A command beyond what the integral can hold: the steady error makes up the rest.
  const double need = k.kp * e + k.integrator_limit;
  const LoopEquilibrium eq = loop_equilibrium(k, need);
  CHECK(eq.error == Approx(e).epsilon(1e-9));
  const double u = pid_loop(k, eq.error, 0.0, eq.integral, steady);
  CHECK(steady == Approx(0.0).margin(1e-12));
  CHECK(u == Approx(need).epsilon(1e-9));  // the output held at the limit plus kp e
  // Inside the limit the loop integrates the error as a plain PI, and holds its command with no error.
  double inside = 0.0;
  pid_loop(k, e, 0.0, 0.5 * at_limit, inside);
  CHECK(inside == e);
  CHECK(loop_equilibrium(k, 0.5 * k.integrator_limit).error == 0.0);
}

TEST_CASE("a limit's rounded corner: continuous with a continuous slope, within w/4 of the clamp, and invertible", "[vehicle][control]") {
  // soft_limit (physics/pid.hpp) is the clamp outside the corners |x| in [L - w, L + w], w = 0.05 L, and a
  // parabola inside them. Checked on a fine grid: the value never leaves the clamp by more than w / 4, the
  // slope (central differences, h = 1e-6 L) is 1 below the corner, 0 above it, within [0, 1] inside it and
  // changes by at most h / (2 w) per grid point (a hard clamp's slope jumps by 1); the corner's inverse
  // gives back x; and in a corner the loop's equilibrium holds its command (dI/dt = 0) with an error of at
  // most w / kp beyond what the clamp would leave.
  const double L = 0.04, w = kSoftCorner * L, h = 1e-6 * L;
  double worst_gap = 0.0, worst_jump = 0.0, prev_slope = 1.0;
  for (double x = 0.5 * L; x <= 1.5 * L; x += h) {
    const double y = soft_limit(x, L), slope = (soft_limit(x + 0.5 * h, L) - soft_limit(x - 0.5 * h, L)) / h;
    worst_gap = std::max(worst_gap, std::abs(y - std::clamp(x, -L, L)));
    worst_jump = std::max(worst_jump, std::abs(slope - prev_slope));
    prev_slope = slope;
    CHECK(soft_limit(-x, L) == -y);
    if (x < L - w - h) CHECK(y == x);
    if (x > L + w + h) CHECK(y == L);
    if (slope < -1e-6 || slope > 1.0 + 1e-6) FAIL("slope " << slope << " at x = " << x);
    if (x <= L + w) CHECK(soft_limit_inverse(y, L) == Approx(x).margin(1e-6 * L));
  }
  CHECK(worst_gap <= 0.25 * w * (1.0 + 1e-9));
  CHECK(worst_gap > 0.24 * w);
  CHECK(worst_jump < 2.0 * h / (2.0 * w) + 1e-6);
  Pid k;
  k.kp = 0.15, k.ki = 0.03, k.integrator_limit = L;
  for (double need : {0.96 * L, 0.99 * L, L, 1.02 * L}) {
    const LoopEquilibrium eq = loop_equilibrium(k, need);
    double rate = 1.0;
    const double u = pid_loop(k, eq.error, 0.0, eq.integral, rate);
    INFO("need " << need / L << " L");
    CHECK(rate == Approx(0.0).margin(1e-9));
    CHECK(u == Approx(need).epsilon(1e-9));
    CHECK(k.kp * std::abs(eq.error) <= w + std::max(0.0, need - L) + 1e-12);
  }
}

TEST_CASE("esdirk3 holds a trimmed steady tow whose depth loop and governor sit at their limits", "[vehicle][control][implicit]") {
  // 100 m on 160 m at 2600 rpm: power limited (the governor's rack at 1) and the RMV's depth loop at an
  // integral limit of 2.46 deg (the calibration's before 2026-12-18; the shipped depth loop has no integral
  // now), both with a steady error. With conditional integration the integrals' rates
  // jumped there, and esdirk3 at its default tolerances needed about 190 steps in the first 5 s of this
  // tow and 10 000 in the 200 s default-study case (default-study case 29); on 2026-12-17 the same kind of
  // jump moved the level RMV depth of default-study case 33 by 0.4 m. Bounds: a steady tow needs no more
  // than a few steps per max_step_s (5 s), and follows RK4 at its shipped 0.05 s (the fuel burn moves the
  // tow slowly) within 1 mm of RMV depth and 1e-5 of tension.
  const std::vector<std::string> sets{"vehicle.guidance.turn=null", "simulation.duration_s=120", "cable.length_m=160",
                                      "towfish.control.depth_setpoint_m=100", "vehicle.propulsion.governor.rpm_setpoint=2600",
                                      "vehicle.fuel.fill=0.1", "vehicle.tanks.0.fill=0.8", "vehicle.control.depth.kp=0.15",
                                      "vehicle.control.depth.ki=0.03", "vehicle.control.depth.integrator_limit_deg=2.46"};
  std::vector<std::string> implicit = sets;
  implicit.push_back("simulation.integrator=esdirk3");
  const Model m = load("default.yaml", implicit), ref = load("default.yaml", sets);
  const SteadyState ss = trim(m);
  REQUIRE(ss.vehicle.power_limited);
  const RunResult r = run_simulation(m, ss.x), rk4 = run_simulation(ref, ss.x);
  INFO(r.status.str() << "; " << r.stats.accepted << " steps, " << r.stats.rejected << " rejected");
  REQUIRE(r.status.code == RunStatus::Code::ok);
  REQUIRE(rk4.status.code == RunStatus::Code::ok);
  CHECK(r.stats.accepted < 80);
  const auto &depth = channel(r, "rmv_depth"), &depth_ref = channel(rk4, "rmv_depth");
  const auto &tension = channel(r, "tension_top"), &tension_ref = channel(rk4, "tension_top");
  REQUIRE(depth.size() == depth_ref.size());
  double depth_err = 0.0, tension_err = 0.0;
  for (std::size_t i = 0; i < depth.size(); ++i) {
    depth_err = std::max(depth_err, std::abs(depth[i] - depth_ref[i]));
    tension_err = std::max(tension_err, std::abs(tension[i] / tension_ref[i] - 1.0));
  }
  CHECK(depth_err < 1e-3);
  CHECK(tension_err < 1e-5);
}

TEST_CASE("RMV alone: steady speed rises with rpm", "[vehicle]") {
  double prev = 0.0;
  for (double rpm : {1800.0, 2200.0, 2600.0}) {
    const SteadyState s = trim(alone({"vehicle.propulsion.governor.rpm_setpoint=" + std::to_string(rpm)}));
    INFO(rpm << " rpm: " << s.vehicle.speed << " m/s");
    CHECK(s.vehicle.speed > prev + 0.2);
    prev = s.vehicle.speed;
  }
}

TEST_CASE("RMV alone: depth and pitch return to their set points after a disturbance", "[vehicle][control]") {
  // The estimate's depth loop, with its integral: the calibrated one has none and holds a steady error.
  const Model m = alone({"simulation.duration_s=90", "vehicle.guidance.turn=null", "vehicle.control.depth.kp=0.15",
                         "vehicle.control.depth.ki=0.03"});
  Eigen::VectorXd x = trim(m).x;
  const int o = m.layout.top.pose;
  x[o + 2] += 0.4;  // 0.4 m deeper
  const Eigen::Quaterniond q = Eigen::Quaterniond(x[o + 3], x[o + 4], x[o + 5], x[o + 6]) *
                               Eigen::AngleAxisd(2.0 * 3.14159265358979 / 180.0, Eigen::Vector3d::UnitY());
  x.segment<4>(o + 3) << q.w(), q.x(), q.y(), q.z();
  const RunResult r = run_simulation(m, x);
  INFO(r.status.str());
  REQUIRE(r.status.code == RunStatus::Code::ok);
  // Bounds: 2 cm of depth and 0.1 deg of pitch after 90 s (the loops' settling time is about 30 s).
  CHECK(std::abs(channel(r, "rmv_depth").back() - 3.0) < 0.02);
  CHECK(std::abs(channel(r, "rmv_pitch").back()) < 0.1 * 3.14159265358979 / 180.0);
  // The calibrated loop, without integral: back to the trim's depth, which misses the set point by the
  // steady error that holds the planes' trim (kp e = the plane angle the buoyancy needs).
  const Model p = alone({"simulation.duration_s=90", "vehicle.guidance.turn=null"});
  REQUIRE(p.top.vehicle.loops[kChDepth].ki == 0.0);
  const SteadyState ps = trim(p);
  Eigen::VectorXd y = ps.x;
  y[o + 2] += 0.4;
  const RunResult rp = run_simulation(p, y);
  REQUIRE(rp.status.code == RunStatus::Code::ok);
  INFO("trim depth " << ps.vehicle.depth << " m, after 90 s " << channel(rp, "rmv_depth").back() << " m");
  CHECK(std::abs(ps.vehicle.depth - 3.0) > 0.01);
  CHECK(std::abs(channel(rp, "rmv_depth").back() - ps.vehicle.depth) < 0.02);
  CHECK(std::abs(channel(rp, "rmv_pitch").back()) < 0.1 * 3.14159265358979 / 180.0);
  // A loop without integral keeps its integral state where the trim put it (0), under its steady error
  // and the 0.4 m disturbance (it used to integrate the error, unused, without bound).
  CHECK(ps.x[p.layout.top.control + kChDepth] == 0.0);
  CHECK(rp.final_state[p.layout.top.control + kChDepth] == 0.0);
}

TEST_CASE("limit: an infinitely heavy tow vehicle reproduces the prescribed tow point", "[vehicle][limit]") {
  // The vehicle's whole mass matrix x 1e6 (loads unchanged, so it stays in trim) moves at its
  // trim velocity; the towfish is disturbed by a depth step of its autopilot; the prescribed run tows the
  // same cable and towfish from the same point at the same velocity. Both at RK4's fixed step, so that the
  // two runs' integration errors are alike and far below the bounds (under esdirk3 at its default
  // tolerances, two different step sequences differ by 5.9e-4 of tension and 1.3 mm of depth).
  Model heavy = load("default.yaml", {"vehicle.guidance.turn=null", "simulation.duration_s=60",
                                      "simulation.integrator=rk4", "simulation.step_s=0.05"});
  SteadyState ss = trim(heavy);
  const Eigen::Vector3d tow0 = joint_position(heavy, 0.0, ss.x, 0);
  heavy.top.vehicle.inertia_scale = 1e6;
  heavy.bottom.towfish.control.depth_setpoint = 90.0;
  const RunResult a = run_simulation(heavy, ss.x);
  std::ostringstream speed, depth;
  speed.precision(17);
  depth.precision(17);
  speed << "tow_point.speed_m_s=" << ss.vehicle.speed;
  depth << "tow_point.depth_m=" << tow0.z();
  Model pres = load("prescribed.yaml", {"tow_point.motion=straight", "tow_point.speed_kn=null", speed.str(), depth.str(),
                                        "simulation.duration_s=60", "simulation.integrator=rk4", "simulation.step_s=0.05"});
  const Eigen::VectorXd xp = trim(pres).x;
  pres.bottom.towfish.control.depth_setpoint = 90.0;
  const RunResult b = run_simulation(pres, xp);
  INFO(a.status.str());
  REQUIRE(a.status.code == RunStatus::Code::ok);
  INFO(b.status.str());
  REQUIRE(b.status.code == RunStatus::Code::ok);
  const auto &ta = channel(a, "tension_top"), &tb = channel(b, "tension_top");
  const auto &da = channel(a, "depth"), &db = channel(b, "depth");
  double worst_t = 0, worst_d = 0;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    worst_t = std::max(worst_t, std::abs(ta[i] - tb[i]) / tb[i]);
    worst_d = std::max(worst_d, std::abs(da[i] - db[i]));
  }
  INFO("tension " << worst_t << ", depth " << worst_d << " m");
  // The towfish moves 10 m; the heavy vehicle's residual motion is 1e-6 of a free one's: 1e-4 of tension
  // and 1 mm of depth allow for it.
  CHECK(db.front() - db.back() > 5.0);
  CHECK(worst_t < 1e-4);
  CHECK(worst_d < 1e-3);
}

TEST_CASE("Newton's third law at both tow points, and each body obeys M nudot = tau + J^T f", "[vehicle][coupling]") {
  const Model m = load("default.yaml");
  Eigen::VectorXd x = trim(m).x;
  x.segment<6>(m.layout.top.pose + 7) += (Vec6() << 0.2, 0.1, -0.1, 0.02, 0.03, -0.01).finished();
  x.segment<6>(m.layout.bottom.pose + 7) += (Vec6() << 0.3, -0.2, 0.4, 0.05, -0.08, 0.1).finished();
  Scratch s(m);
  Eigen::VectorXd xd(m.layout.size);
  calc_derivative(m, 0.0, x, s, xd);
  for (const auto& [es, slots, f] : {std::tuple{&s.top, &m.layout.top, s.tow_force_n},
                                     std::tuple{&s.bottom, &m.layout.bottom, s.end_force_n}}) {
    const Eigen::Vector3d f_b = es->pose.R.transpose() * f;
    Vec6 cable;
    cable << f_b, es->tow_b.cross(f_b);
    const Vec6 residual = es->M * xd.segment<6>(slots->pose + 7) - es->tau - cable;
    CHECK(residual.norm() < 1e-8 * (es->tau.norm() + cable.norm()));
  }
}

TEST_CASE("momentum: fluid loads and thrust off, the horizontal momentum of RMV + cable + towfish is conserved",
          "[vehicle][conservation]") {
  // Only gravity, buoyancy and the mast's hydrostatics act (all vertical): horizontal momentum stays.
  const std::vector<std::string> sets = {"vehicle.guidance.turn=null", "simulation.duration_s=3", "simulation.integrator=rk4", "simulation.step_s=0.005",
                                         "vehicle.control.enabled=false", "towfish.control.enabled=false"};
  const Eigen::VectorXd x0 = trim(load("default.yaml", sets)).x;  // a state away from equilibrium once fluid is off
  std::vector<std::string> off = sets;
  off.push_back("environment.fluid_loads=false");  // also drops the added mass from the mass matrices
  const Model m = load("default.yaml", off);
  const RunResult r = run_simulation(m, x0);
  INFO(r.status.str());
  REQUIRE(r.status.code == RunStatus::Code::ok);
  // Momentum of every part: the body blocks from M_rb, the joints from their lumped masses.
  auto momentum = [&](const Eigen::VectorXd& x) {
    Scratch s(m);
    Eigen::VectorXd xd(m.layout.size);
    calc_derivative(m, m.sim.duration, x, s, xd);
    Eigen::Vector3d p = s.top.pose.R * (s.top_out.mass.M_rb * s.top.pose.nu).head<3>() +
                        s.bottom.pose.R * (m.bottom.towfish.mass_rb * s.bottom.pose.nu).head<3>();
    const auto& Lk = m.cable.link_length;
    for (int j = 0; j <= m.layout.links; ++j)  // fluid loads off: joint j carries half of each adjacent link
      p += 0.5 * m.cable.mass_per_length * ((j >= 1 ? Lk[j - 1] : 0.0) + (j < m.layout.links ? Lk[j] : 0.0)) * s.v[j];
    return p;
  };
  const Eigen::Vector3d p0 = momentum(x0), p1 = momentum(r.final_state);
  INFO("p0 " << p0.transpose() << " p1 " << p1.transpose());
  // RK4 keeps linear invariants exactly; the post-step link projection does not (it moves each joint by
  // the step's drift). Measured 1.7e-6 of the momentum over 600 steps; 1e-5 bounds it, and a missing or
  // wrong-signed cable force at either tow point breaks it by far more (a 1 % error in the top force is 1e-2).
  CHECK((p1 - p0).head<2>().norm() < 1e-5 * p0.norm());
}

TEST_CASE("mast: released at rest, the vehicle heaves to the depth where the mast's buoyancy balances its weight",
          "[vehicle][hydrostatics]") {
  // Mast and CG on the vertical through the centre of buoyancy (no pitch coupling), engine stopped. The
  // estimate's fixed mass (the calibrated ballast, 100 kg more, sinks the vehicle with both tanks full).
  Model m = alone({"vehicle.mast.x_m=0", "vehicle.mass.fixed_mass_kg=4493", "vehicle.mass.fixed_cg_m=[0, 0, 0.257]",
                   "vehicle.tanks.0.position_m=[0, 0, 0.1]",
                   "vehicle.tanks.1.position_m=[0, 0, 0.1]", "vehicle.tanks.0.fill=1", "vehicle.tanks.1.fill=1", "vehicle.fuel.position_m=[0, 0, 0.25]",
                   "vehicle.control.enabled=false", "vehicle.guidance.turn=null", "simulation.duration_s=1500",
                   "simulation.integrator=rk4", "simulation.step_s=0.1", "vehicle.propulsion.governor.kp_per_rpm=0",
                   "vehicle.propulsion.governor.ki_per_rpm_s=0"});
  const Vehicle& v = m.top.vehicle;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.layout.size);
  const BodySlots& B = m.layout.top;
  x[B.pose + 2] = 3.0;
  x[B.pose + 3] = 1.0;
  for (int i = 0; i < B.tank_count; ++i) x[B.tanks + i] = v.tanks[i].initial;
  x[B.fuel] = v.fuel.initial_fill;
  const RunResult r = run_simulation(m, x);
  INFO(r.status.str());
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const double mass = channel(r, "rmv_mass").back();
  // Closed form: rho (V_hull + A_s l) = m, foot at the hull top (depth z - R).
  const double l = (mass - m.env.rho * v.hull_volume) / (m.env.rho * v.mast.section_area);
  const double z_eq = l + 0.5 * v.hull.diameter;
  INFO("closed form " << z_eq << " m, simulated " << channel(r, "rmv_depth").back() << " m");
  REQUIRE(l > 0.0);
  REQUIRE(l < v.mast.height);  // the mast pierces the surface: there is an equilibrium to float at
  // 1 cm: the heave oscillation (period about 25 s) decays under cross-flow drag; 1500 s leave < 1 cm.
  CHECK(std::abs(channel(r, "rmv_depth").back() - z_eq) < 0.01);
}

TEST_CASE("Kirchhoff: a body with a general added mass and a CG offset conserves energy and both impulses",
          "[vehicle][rigid_body]") {
  // Free body in ideal fluid, no gravity: (M_RB + M_A) nudot = -C_RB(nu) nu - C_A(nu) nu. A sign error in any
  // Coriolis term breaks the impulse balance even where energy survives.
  const Mat6 Mrb = rigid_body_mass(500.0, Eigen::Vector3d(0.1, -0.05, 0.2), Eigen::Vector3d(80, 300, 320).asDiagonal());
  Mat6 Ma = Mat6::Zero();
  Ma.diagonal() << 30, 400, 450, 40, 380, 360;
  Ma(1, 5) = Ma(5, 1) = -60;  // Y_rdot
  Ma(2, 4) = Ma(4, 2) = 55;   // Z_qdot
  Ma(1, 3) = Ma(3, 1) = 20;   // Y_pdot
  const Mat6 M = Mrb + Ma;
  const Eigen::LLT<Mat6> llt(M);
  Vec6 nu;
  nu << 2.0, 0.3, -0.2, 0.4, -0.3, 0.5;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  auto impulse = [&](const Vec6& n, const Eigen::Quaterniond& qq, const Eigen::Vector3d& rr) {
    const Vec6 h = M * n;
    const Eigen::Matrix3d R = qq.toRotationMatrix();
    Vec6 out;
    out << R * h.head<3>(), R * h.tail<3>() + rr.cross(R * h.head<3>());
    return out;
  };
  auto f = [&](const Vec6& n) { return Vec6(llt.solve(-coriolis_times_nu(Mrb, n) - coriolis_times_nu(Ma, n))); };
  const double E0 = 0.5 * nu.dot(M * nu);
  const Vec6 P0 = impulse(nu, q, r);
  const double h = 1e-3;
  for (int k = 0; k < 5000; ++k) {  // RK4 on nu, and on the pose with the mid-step velocity
    const Vec6 k1 = f(nu), k2 = f(nu + 0.5 * h * k1), k3 = f(nu + 0.5 * h * k2), k4 = f(nu + h * k3);
    const Vec6 nu_mid = nu + 0.5 * h * k1 + 0.125 * h * h * (k2 - k1);
    const Eigen::Vector3d w = nu_mid.tail<3>();
    r += q.toRotationMatrix() * (Eigen::AngleAxisd(0.5 * h * w.norm(), w.normalized()).toRotationMatrix() * nu_mid.head<3>()) * h;
    q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(h * w.norm(), w.normalized()))).normalized();
    nu += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  CHECK(0.5 * nu.dot(M * nu) == Approx(E0).epsilon(1e-9));
  // The angular impulse in inertial axes about a fixed point: constant up to the pose integration's
  // second-order error (h^2 ~ 1e-6 relative).
  const Vec6 P1 = impulse(nu, q, r);
  CHECK((P1.head<3>() - P0.head<3>()).norm() < 1e-5 * P0.head<3>().norm());
  CHECK((P1.tail<3>() - P0.tail<3>()).norm() < 1e-4 * P0.norm());
  // The same check with the sign of one Coriolis half flipped fails (the test can catch what it names).
  auto f_bad = [&](const Vec6& n) {
    Vec6 c = coriolis_times_nu(Ma, n);
    c.tail<3>() = -c.tail<3>();
    return Vec6(llt.solve(-coriolis_times_nu(Mrb, n) - c));
  };
  Vec6 nb;
  nb << 2.0, 0.3, -0.2, 0.4, -0.3, 0.5;
  for (int k = 0; k < 5000; ++k) {
    const Vec6 k1 = f_bad(nb), k2 = f_bad(nb + 0.5 * h * k1), k3 = f_bad(nb + 0.5 * h * k2), k4 = f_bad(nb + h * k3);
    nb += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  CHECK(std::abs(0.5 * nb.dot(M * nb) - E0) > 1e-3 * E0);
}

TEST_CASE("mast: its strip added mass follows its immersion, in sway, roll and yaw", "[vehicle][mast]") {
  // The strips were integrated once, over the nominal immersion (the depth set point's 2.5 m); the
  // calibrated RMV trims at 3.42 m, 2.92 m immersed, and heels and heaves in turns.
  const Model m = load("default.yaml", {});
  const Vehicle& v = m.top.vehicle;
  REQUIRE(v.mast_strips);
  const double per_length = m.env.rho * 3.14159265358979323846 * 0.25 * v.mast.chord * v.mast.chord;
  for (double depth : {3.0, 3.42, 4.5}) {
    const double l = std::clamp(depth + v.mast.foot_z, 0.0, v.mast.height);
    const Mat6 A = mast_added_mass(v.mast, m.env.rho, l);
    // Midpoint strips of 1 mm: the integrals to 1e-6.
    Mat6 strips = Mat6::Zero();
    const int n = static_cast<int>(std::ceil(l / 1e-3));
    for (int i = 0; i < n; ++i) {
      const double dz = l / n, z = v.mast.foot_z - (i + 0.5) * dz, ma = per_length * dz;
      strips(1, 1) += ma;
      strips(3, 3) += z * z * ma;
      strips(1, 3) -= z * ma;
      strips(5, 5) += v.mast.x * v.mast.x * ma;
      strips(1, 5) += v.mast.x * ma;
      strips(3, 5) -= v.mast.x * z * ma;
    }
    INFO("depth " << depth << " m, immersion " << l << " m");
    for (auto [i, j] : {std::pair{1, 1}, {3, 3}, {1, 3}, {5, 5}, {1, 5}, {3, 5}}) {
      CHECK(A(i, j) == Approx(strips(i, j)).epsilon(1e-6));
      CHECK(A(j, i) == A(i, j));
    }
    // The vehicle's loads carry it at the immersion of their state: upright at `depth`, the hull's and
    // the given roll part plus the mast's.
    std::vector<double> tanks;
    for (const BallastTank& t : v.tanks) tanks.push_back(t.initial);
    const MassProperties mp = vehicle_mass_properties(v, m.env.rho, tanks.data(), v.fuel.initial_fill);
    const std::vector<double> deflections(v.surfaces.size(), 0.0);
    Vec6 nu = Vec6::Zero();
    nu[0] = 5.0;
    const VehicleLoads loads = vehicle_loads(v, m.env, mp, Eigen::Vector3d(0, 0, depth), Eigen::Matrix3d::Identity(),
                                             nu, deflections.data(), Vec6::Zero());
    CHECK(loads.mast.immersion == Approx(l).epsilon(1e-12));
    CHECK((loads.added_mass - v.added_mass - A).norm() < 1e-9 * A.norm());
  }
  // Heeled 20 deg at 3.42 m: the immersed length along the tilted mast, d_foot / cos(heel), and the added
  // mass over it.
  {
    std::vector<double> tanks;
    for (const BallastTank& t : v.tanks) tanks.push_back(t.initial);
    const MassProperties mp = vehicle_mass_properties(v, m.env.rho, tanks.data(), v.fuel.initial_fill);
    const std::vector<double> deflections(v.surfaces.size(), 0.0);
    const double heel = 20.0 * 3.14159265358979323846 / 180.0;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(heel, Eigen::Vector3d::UnitX()).toRotationMatrix();
    Vec6 nu = Vec6::Zero();
    nu[0] = 5.0;
    const VehicleLoads loads =
        vehicle_loads(v, m.env, mp, Eigen::Vector3d(0, 0, 3.42), R, nu, deflections.data(), Vec6::Zero());
    const double foot_depth = 3.42 + v.mast.foot_z * std::cos(heel);  // the foot at (x, 0, foot_z), heeled
    const double l = std::min(foot_depth / std::cos(heel), v.mast.height);
    CHECK(loads.mast.immersion == Approx(l).epsilon(1e-12));
    CHECK((loads.added_mass - v.added_mass - mast_added_mass(v.mast, m.env.rho, l)).norm() < 1e-9 * loads.added_mass.norm());
    CHECK(l > 3.42 + v.mast.foot_z);  // heeled, more of the mast is under water than upright
  }
  // 2.5 m immersed: the 986 kg of sway of configs/vehicles/dolphin-mk2.md.
  CHECK(mast_added_mass(v.mast, m.env.rho, 2.5)(1, 1) == Approx(986.0).margin(1.0));
  CHECK(mast_added_mass(v.mast, m.env.rho, 0.0).isZero());
}

TEST_CASE("fuel: a fuller fuel state changes mass and BG by what the bag contents predict", "[vehicle][mass]") {
  const Model m = alone();
  const Vehicle& v = m.top.vehicle;
  std::vector<double> tanks;
  for (const auto& t : v.tanks) tanks.push_back(t.initial);
  const MassProperties empty = vehicle_mass_properties(v, m.env.rho, tanks.data(), 0.0);
  const MassProperties full = vehicle_mass_properties(v, m.env.rho, tanks.data(), 1.0);
  // Burning all fuel replaces V rho_f of fuel by V rho of sea water.
  CHECK(empty.mass - full.mass == Approx(v.fuel.volume * (m.env.rho - v.fuel.fuel_density)).epsilon(1e-12));
  const double dz = (empty.mass * empty.cg_b.z() - full.mass * full.cg_b.z()) / (empty.mass - full.mass);
  CHECK(dz == Approx(v.fuel.position_b.z()).epsilon(1e-9));  // the change sits at the bags' centroid
}

TEST_CASE("config: a mixed-up vehicle gives one located error each", "[vehicle][config]") {
  auto problems = [](const std::vector<std::string>& sets) {
    try {
      load("default.yaml", sets);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string no_prop = problems({"vehicle.propulsion.propeller=null"});
  CHECK(no_prop.find("vehicle.propulsion.propeller") != std::string::npos);
  const std::string late = problems({"vehicle.tanks.0.schedule=[{start_s: 250, duration_s: 100, rate_m3_s: 0.001}]"});
  CHECK(late.find("ends after simulation.duration_s") != std::string::npos);
  const std::string neg = problems({"vehicle.fuel.fill=-0.1"});
  CHECK(neg.find("vehicle.fuel.fill") != std::string::npos);
  const std::string sign = problems({"vehicle.surfaces.4.allocation.yaw=1"});
  CHECK(sign.find("yaw channel pushes the wrong way") != std::string::npos);
}

TEST_CASE("docked: the towfish carried on the vehicle is one rigid body, and a very short scope approaches it",
          "[vehicle][limit]") {
  const Model d = load("default.yaml", {"end_body.type=docked", "vehicle.guidance.turn=null"});
  REQUIRE(d.layout.links == 0);
  REQUIRE_FALSE(d.layout.bottom.present());
  Eigen::VectorXd x = trim(d).x;
  x.segment<6>(d.layout.top.pose + 7) += (Vec6() << 0.2, 0.1, -0.1, 0.02, 0.03, -0.01).finished();
  Scratch s(d);
  Eigen::VectorXd xd(d.layout.size);
  calc_derivative(d, 0.0, x, s, xd);
  // One rigid body: the vehicle's mass matrix and loads plus the towfish's, carried to the vehicle origin by
  // the rigid transform of its origin p = r_tow,vehicle - r_tow,towfish (computed here from the parts).
  const Towfish& f = d.bottom.towfish;
  const Eigen::Vector3d p = d.top.vehicle.tow_point_b - f.tow_point_b;
  Mat6 H = Mat6::Identity();
  H.topRightCorner<3, 3>() = -skew(p);
  const BodyPose pose = s.top.pose;
  std::vector<double> zero(f.surfaces.size(), 0.0);
  const Vec6 tau_f = towfish_loads(f, d.env, pose.R, H * pose.nu, zero.data());
  Model alone_m = load("default.yaml", {"end_body=null", "cable=null", "towfish=null", "vehicle.guidance.turn=null"});
  Scratch sa(alone_m);
  Eigen::VectorXd xda(alone_m.layout.size);
  calc_derivative(alone_m, 0.0, x, sa, xda);  // same layout: the vehicle block only
  const Mat6 M = sa.top.M + H.transpose() * f.mass_total * H;
  const Vec6 nudot = M.llt().solve(sa.top.tau + H.transpose() * tau_f);
  CHECK((xd.segment<6>(d.layout.top.pose + 7) - nudot).norm() < 1e-9 * nudot.norm());
  // A 1 m, one-link cable with the towfish 1 m under the tow point: trim speed and power within 0.5 %
  // (measured 0.14 % and 0.1 %: the link's own drag and the towfish's changed attitude).
  const SteadyState sd = trim(d);
  const SteadyState ss = trim(load("default.yaml", {"cable.length_m=1", "cable.links=1", "towfish.control.depth_setpoint_m=4",
                                                    "vehicle.guidance.turn=null"}));
  CHECK(ss.vehicle.speed == Approx(sd.vehicle.speed).epsilon(5e-3));
  CHECK(ss.vehicle.power == Approx(sd.vehicle.power).epsilon(5e-3));
}

TEST_CASE("the towfish channels of a docked towfish are the vehicle's at its tow point, and NaN for a vehicle alone",
          "[vehicle][limit][output]") {
  // Docked: the towfish rides at the vehicle's tow point with the vehicle's axes, so its depth is the
  // vehicle's plus the rotated offset p = r_tow,vehicle - r_tow,towfish, its speed the vehicle's at that point
  // (p is within 1 m of the origin and the yaw rate 0 in straight flight: within 1e-9 of the vehicle's), its
  // roll and pitch the vehicle's. Before, all of them were 0 and the layback was the distance run.
  const Model d = load("default.yaml", {"end_body.type=docked", "vehicle.guidance.turn=null", "simulation.duration_s=5"});
  const RunResult r = run_simulation(d, trim(d).x);
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const Eigen::Vector3d p = d.top.vehicle.tow_point_b - d.bottom.towfish.tow_point_b;
  const auto &depth = channel(r, "depth"), &rmv_depth = channel(r, "rmv_depth"), &pitch = channel(r, "pitch");
  const auto &speed = channel(r, "speed_through_water"), &rmv_speed = channel(r, "rmv_speed");
  const auto &roll = channel(r, "roll"), &rmv_roll = channel(r, "rmv_roll"), &rmv_pitch = channel(r, "rmv_pitch");
  const auto& layback = channel(r, "layback");
  for (std::size_t i = 0; i < depth.size(); ++i) {
    const double th = rmv_pitch[i], ph = rmv_roll[i];
    CHECK(depth[i] == Approx(rmv_depth[i] - std::sin(th) * p.x() + std::cos(th) * std::sin(ph) * p.y() +
                             std::cos(th) * std::cos(ph) * p.z()).margin(1e-9));
    CHECK(speed[i] == Approx(rmv_speed[i]).epsilon(1e-6));
    CHECK(roll[i] == rmv_roll[i]);
    CHECK(pitch[i] == rmv_pitch[i]);
    CHECK(layback[i] < 1.0);
  }
  // The vehicle alone tows nothing: no towfish depth, speed, attitude or layback (NaN), and no tension.
  const Model alone = load("default.yaml", {"end_body=null", "cable=null", "towfish=null", "vehicle.guidance.turn=null",
                                            "simulation.duration_s=5"});
  const RunResult a = run_simulation(alone, trim(alone).x);
  REQUIRE(a.status.code == RunStatus::Code::ok);
  for (const char* n : {"depth", "speed_through_water", "roll", "pitch", "layback", "end_x"})
    for (double v : channel(a, n)) CHECK(std::isnan(v));
  for (double v : channel(a, "tension_top")) CHECK(v == 0.0);
}

TEST_CASE("the smallest link tension is recorded signed, and a cable in compression is warned of", "[vehicle][output]") {
  // Oracle: the channel at t = 0 is the smallest of the link tensions of the derivative at the trim.
  const Model m = load("default.yaml", {"vehicle.guidance.turn=null", "simulation.duration_s=2"});
  const Eigen::VectorXd x0 = trim(m).x;
  Scratch s(m);
  Eigen::VectorXd xd(m.layout.size);
  calc_derivative(m, 0.0, x0, s, xd);
  const double lowest = *std::min_element(s.tension.begin(), s.tension.begin() + m.layout.links);
  const RunResult r = run_simulation(m, x0);
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const auto& c = channel(r, "tension_link_min");
  CHECK(c.front() == Approx(lowest).epsilon(1e-9));
  CHECK(c.front() > 0.0);  // a steady tow: every link in tension
  // The default tow on a 100 m circle: the towfish nearly stops as it cuts inside, the cable's weight and
  // inertia push its lower links, and the rigid links carry compression (-1 084 N at 118.5 s, measured
  // 2026-12-25) where a real cable would go slack. `towsim run` says so.
  const auto cli = towsim::test::towsim_cli(std::string("run ") + TOWSIM_CONFIG_DIR +
                                            "/default.yaml --set vehicle.guidance.turn.diameter_m=100 -o " +
                                            (std::filesystem::temp_directory_path() / "towsim-compression.h5").string());
  INFO(cli.out);
  CHECK_THAT(cli.out, Catch::Contains("warning: the cable went into compression (smallest link tension -"));
  const auto calm = towsim::test::towsim_cli(std::string("run ") + TOWSIM_CONFIG_DIR + "/default.yaml -o " +
                                             (std::filesystem::temp_directory_path() / "towsim-no-compression.h5").string());
  CHECK_THAT(calm.out, !Catch::Contains("went into compression"));
}

TEST_CASE("a towfish that rolls over is lost_control in the run and in the run file, not ok or diverged",
          "[vehicle][status]") {
  // The default turn rolls the towfish 0.93 deg at most: a limit of 0.5 deg is crossed in the turn.
  const Model m = load("default.yaml", {"limits.towfish_roll_deg=0.5"});
  const RunResult r = run_simulation(m, trim(m).x);
  CHECK(r.status.code == RunStatus::Code::lost_control);
  CHECK(std::string(r.status.name()) == "lost_control");
  CHECK(r.status.component == "towfish");
  CHECK(r.status.time < m.sim.duration);
}


TEST_CASE("a towfish that loses its depth in a turn is lost_control, and one still descending to it is not",
          "[vehicle][status]") {
  // 400 m of cable at 40 m on a 250 m turn: the towfish spirals inside the circle, slows and sinks to 89 m
  // by t = 220 s with the limit off (measured), so it leaves the 10 m band well inside the run.
  const std::vector<std::string> s = {"towfish.control.depth_setpoint_m=40", "cable.length_m=400", "cable.links=80",
                                      "tow_point.turn.start_s=30", "simulation.duration_s=220"};
  const Model m = load("prescribed.yaml", s);
  REQUIRE(m.sim.towfish_depth_error == 10.0);
  const RunResult r = run_simulation(m, trim(m).x);
  CHECK(r.status.code == RunStatus::Code::lost_control);
  CHECK(r.status.component == "towfish");
  CHECK_THAT(r.status.reason, Catch::Contains("lost its depth") && Catch::Contains("below its set point 40 m") &&
                                  Catch::Contains("limits.towfish_depth_error_m 10"));
  CHECK(r.status.time > 30.0);
  CHECK(r.status.time < m.sim.duration);
  // The same tow with the band wider than the fall: the whole run, ok.
  auto wide = s;
  wide.push_back("limits.towfish_depth_error_m=1000");
  const Model mw = load("prescribed.yaml", wide);
  CHECK(run_simulation(mw, trim(mw).x).status.code == RunStatus::Code::ok);
  // A straight start 163 m below the set point rises towards it for the whole run without reaching the
  // band (105 m at its shallowest, measured): not a loss, since the towfish never held its depth.
  auto straight = s;
  straight.insert(straight.end(), {"initial.shape=straight", "initial.angle_deg=30"});
  const Model ms = load("prescribed.yaml", straight);
  const RunResult rs = run_simulation(ms, initial_state(ms));
  INFO(rs.status.str());
  CHECK(rs.status.code == RunStatus::Code::ok);
}
namespace {

// Settings of a vehicle at rest in still water: engine stopped, autopilot off, no turn.
std::vector<std::string> at_rest(std::vector<std::string> extra) {
  std::vector<std::string> s = {"vehicle.control.enabled=false", "vehicle.guidance.turn=null",
                                "vehicle.propulsion.governor.kp_per_rpm=0", "vehicle.propulsion.governor.ki_per_rpm_s=0"};
  s.insert(s.end(), extra.begin(), extra.end());
  return s;
}

// Hydrostatic equilibrium in heave and pitch, independent of the dynamics: hull buoyancy at the origin
// (the hull's centre of buoyancy), weight at the CG, and the mast's buoyancy rho g A l at the centroid of
// its immersed length l = d_foot / cos(theta), with d_foot = z - x_m sin(theta) + z_foot cos(theta).
// Pitch theta nose up; an inertial vertical force F_z at inertial offset X has the pitch moment -X F_z.
struct Hydrostatic {
  double depth, pitch;
};
Hydrostatic hydrostatic_equilibrium(const Model& m, const MassProperties& mp) {
  const Vehicle& v = m.top.vehicle;
  const double g = m.env.g, W = mp.mass * g, Bh = m.env.rho * g * v.hull_volume;
  auto residual = [&](double z, double th) {
    const double l = (z - v.mast.x * std::sin(th) + v.mast.foot_z * std::cos(th)) / std::cos(th);
    const double Bm = m.env.rho * g * v.mast.section_area * l;
    const double Xg = mp.cg_b.x() * std::cos(th) + mp.cg_b.z() * std::sin(th);
    const double Xm = v.mast.x * std::cos(th) + (v.mast.foot_z - 0.5 * l) * std::sin(th);
    return Eigen::Vector2d(W - Bh - Bm, -W * Xg + Bm * Xm);
  };
  Eigen::Vector2d s(3.0, 0.0);
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector2d r = residual(s[0], s[1]);
    Eigen::Matrix2d J;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d d = Eigen::Vector2d::Zero();
      d[k] = 1e-7;
      J.col(k) = (residual(s[0] + d[0], s[1] + d[1]) - r) / 1e-7;
    }
    s -= J.lu().solve(r);
  }
  return {s[0], s[1]};
}

void start_at(const Model& m, Eigen::VectorXd& x, double depth, double pitch, double roll) {
  const Vehicle& v = m.top.vehicle;
  const BodySlots& B = m.layout.top;
  x = Eigen::VectorXd::Zero(m.layout.size);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  x[B.pose + 2] = depth;
  x[B.pose + 3] = q.w();
  x[B.pose + 4] = q.x();
  x[B.pose + 5] = q.y();
  x[B.pose + 6] = q.z();
  for (int i = 0; i < B.tank_count; ++i) x[B.tanks + i] = v.tanks[i].initial;
  x[B.fuel] = v.fuel.initial_fill;
}

MassProperties mass_at(const Model& m, const std::vector<double>& tanks, double fuel) {
  return vehicle_mass_properties(m.top.vehicle, m.env.rho, tanks.data(), fuel);
}

// A run of `m` (at rest) from the hydrostatic equilibrium of its initial tanks and fuel.
RunResult run_from_rest(const Model& m) {
  const Vehicle& v = m.top.vehicle;
  std::vector<double> tanks;
  for (const BallastTank& t : v.tanks) tanks.push_back(t.initial);
  const Hydrostatic eq = hydrostatic_equilibrium(m, mass_at(m, tanks, v.fuel.initial_fill));
  Eigen::VectorXd x;
  start_at(m, x, eq.depth, eq.pitch, 0.0);
  return run_simulation(m, x);
}

}  // namespace

TEST_CASE("ballast: flooding the bow tank pitches the nose down to the hydrostatic equilibrium", "[vehicle][hydrostatics]") {
  // The bow tank (0.2 m^3 at x = 2.8 m) floods from half to full at 5 l/s from t = 20 s.
  const Model m = alone(at_rest({"vehicle.tanks.0.schedule=[{start_s: 20, duration_s: 20, rate_m3_s: 0.005}]",
                                 "simulation.duration_s=3000", "simulation.integrator=rk4", "simulation.step_s=0.1"}));
  const Vehicle& v = m.top.vehicle;
  const Hydrostatic before = hydrostatic_equilibrium(m, mass_at(m, {0.5 * v.tanks[0].capacity, v.tanks[1].initial}, v.fuel.initial_fill));
  const Hydrostatic after = hydrostatic_equilibrium(m, mass_at(m, {v.tanks[0].capacity, v.tanks[1].initial}, v.fuel.initial_fill));
  REQUIRE(v.tanks[0].initial == Approx(0.5 * v.tanks[0].capacity));
  Eigen::VectorXd x;
  start_at(m, x, before.depth, before.pitch, 0.0);
  const RunResult r = run_simulation(m, x);
  INFO(r.status.str());
  REQUIRE(r.status.code == RunStatus::Code::ok);
  CHECK(channel(r, "rmv_tank_bow").back() == Approx(v.tanks[0].capacity).epsilon(1e-9));
  CHECK(channel(r, "rmv_pitch").front() == Approx(before.pitch).margin(1e-6));  // started at rest in equilibrium
  const double pitch = channel(r, "rmv_pitch").back(), depth = channel(r, "rmv_depth").back();
  INFO("predicted pitch " << after.pitch << " rad, depth " << after.depth << " m; simulated " << pitch << ", " << depth);
  // The nose goes down, by about 12 deg: the mast (690 N/m of heave stiffness) carries the 102.5 kg of
  // water only by immersing 1.5 m more, and far forward of the mast the tank's moment is large.
  CHECK(after.pitch < before.pitch - 0.1);
  // The pitch (period about 15 s) and heave (about 27 s) oscillations decay under cross-flow drag alone;
  // after 3000 s they are within 1 % of the pitch change (2e-3 rad; measured 9e-5) and 1 cm of depth
  // (measured 2 mm).
  CHECK(std::abs(pitch - after.pitch) < 0.01 * std::abs(after.pitch - before.pitch));
  CHECK(std::abs(depth - after.depth) < 0.01);
}

// A tank's schedule makes f jump at its start and end. Error-controlled steps end on both, and the stages
// of a step that ends on one see the schedule as it was before it (run/breakpoints.hpp). Before, esdirk3
// stepped across the end of the 20 s flood of the ballast test above and the tank ended 1.4e-4 m^3 over
// its 0.2 m^3 (its error estimate, filtered by the Newton matrix, does not see a jump in f). Here the bow
// tank floods 0.08 m^3 (to 0.18 of 0.2, so that its capacity's own limit, a kink in the state, stays out
// of it) and the stern tank vents 0.02 m^3. Asked: both end where the schedule puts them within 1e-9, under
// esdirk3 and dopri5 as under RK4, and the schedule's four times are the breakpoints.
TEST_CASE("error-controlled steps end on the schedule's breakpoints: ballast tanks end where the schedule puts them", "[vehicle][implicit]") {
  const std::vector<std::string> sets = {"vehicle.tanks.0.schedule=[{start_s: 20, duration_s: 20, rate_m3_s: 0.004}]",
                                         "vehicle.tanks.1.schedule=[{start_s: 70, duration_s: 10, rate_m3_s: -0.002}]",
                                         "simulation.duration_s=150"};
  for (const char* method : {"esdirk3", "dopri5"}) {
    std::vector<std::string> s = sets;
    s.push_back(std::string("simulation.integrator=") + method);
    const Model m = alone(at_rest(s));
    CHECK(schedule_breakpoints(m) == std::vector<double>{20.0, 40.0, 70.0, 80.0});
    const RunResult r = run_from_rest(m);
    INFO(method << ": " << r.status.str());
    REQUIRE(r.status.code == RunStatus::Code::ok);
    const Vehicle& v = m.top.vehicle;
    CHECK(channel(r, "rmv_tank_bow").back() == Approx(v.tanks[0].initial + 0.08).epsilon(1e-9));
    CHECK(channel(r, "rmv_tank_stern").back() == Approx(v.tanks[1].initial - 0.02).epsilon(1e-9));
  }
}

// A tank commanded past full or empty. Bow tank (0.1 of 0.2 m^3) floods 4 l/s from 20 s for 40 s: full at
// 45 s, the last 15 s of the command left without effect. Stern tank (0.1 m^3) vents 3 l/s from 50 s for
// 50 s, empty at 50 + 0.1 / 0.003 = 83.3 s; from 90 s a 1 l/s flood overlaps the vent (net -2 l/s on an
// empty tank: nothing) and runs on alone from 100 to 110 s: 0.01 m^3 at the end. Asked: the flow is these
// intervals (closed form, to rounding); its ends are breakpoints; a run under esdirk3 and dopri5 never takes
// a tank past full or empty (1e-12 m^3: rounding) and ends each where the flow puts it (1e-9); rk4's fixed
// 0.05 s steps straddle the fill and empty times and end within one step's flow (4 l/s x 0.05 s).
TEST_CASE("ballast: a tank commanded past full or empty stops there, and error-controlled steps end where it does",
          "[vehicle][implicit]") {
  const std::vector<std::string> sets = {
      "vehicle.tanks.0.schedule=[{start_s: 20, duration_s: 40, rate_m3_s: 0.004}]",
      "vehicle.tanks.1.schedule=[{start_s: 50, duration_s: 50, rate_m3_s: -0.003}, {start_s: 90, duration_s: 20, rate_m3_s: 0.001}]",
      "simulation.duration_s=150"};
  const Model base = alone(at_rest(sets));
  const BallastTank &bow = base.top.vehicle.tanks[0], &stern = base.top.vehicle.tanks[1];
  REQUIRE(bow.flow.size() == 1);
  CHECK(bow.flow[0].start == 20.0);
  CHECK(bow.flow[0].end == Approx(45.0).epsilon(1e-12));
  CHECK(bow.flow[0].rate == 0.004);
  REQUIRE(stern.flow.size() == 2);
  CHECK(stern.flow[0].start == 50.0);
  CHECK(stern.flow[0].end == Approx(50.0 + 0.1 / 0.003).epsilon(1e-12));
  CHECK(stern.flow[1].start == 100.0);
  CHECK(stern.flow[1].end == 110.0);
  CHECK(stern.flow[1].rate == 0.001);
  CHECK(tank_water(bow, 150.0) == Approx(0.2).epsilon(1e-12));
  CHECK(tank_water(stern, 95.0) == 0.0);
  CHECK(tank_water(stern, 150.0) == Approx(0.01).epsilon(1e-12));
  const std::vector<double> breaks = schedule_breakpoints(base);
  CHECK(std::count_if(breaks.begin(), breaks.end(), [](double b) { return std::abs(b - 45.0) < 1e-9; }) == 1);
  CHECK(std::count_if(breaks.begin(), breaks.end(), [](double b) { return std::abs(b - (50.0 + 0.1 / 0.003)) < 1e-9; }) == 1);
  for (const char* method : {"esdirk3", "dopri5", "rk4"}) {
    std::vector<std::string> s = sets;
    s.push_back(std::string("simulation.integrator=") + method);
    if (std::string(method) == "rk4") s.push_back("simulation.step_s=0.05");
    const Model m = alone(at_rest(s));
    const RunResult r = run_from_rest(m);
    INFO(method << ": " << r.status.str());
    REQUIRE(r.status.code == RunStatus::Code::ok);
    const std::vector<double>& b = channel(r, "rmv_tank_bow");
    const std::vector<double>& st = channel(r, "rmv_tank_stern");
    const bool fixed = std::string(method) == "rk4";
    const double tol = fixed ? 0.004 * 0.05 : 1e-9, slack = fixed ? 0.004 * 0.05 : 1e-12;
    CHECK(*std::max_element(b.begin(), b.end()) <= 0.2 + slack);
    CHECK(*std::min_element(st.begin(), st.end()) >= -slack);
    CHECK(b.back() == Approx(0.2).margin(tol));
    CHECK(st.back() == Approx(0.01).margin(tol));
  }
}

TEST_CASE("fuel: a run whose bags empty while the engine runs ends out of fuel, when the burn says", "[vehicle][propulsion]") {
  // The default tow with 0.3 kg of fuel (fill 5e-4 of 0.75 m^3 at 800 kg/m^3), straight: the steady power P
  // burns it at sfc P, so the bags are empty at t = m / (sfc P), about 19 s at 226 kW and 0.25 kg/kWh.
  // rk4 at 0.05 s ends at the end of the step that empties them; esdirk3 and dopri5 end their steps about
  // there (the fuel left over the burn rate), where steady flight would let them take 5 s steps. Each
  // within 1 % (the power varies less than that in straight, trimmed flight) plus 0.05 s.
  for (const char* method : {"rk4", "esdirk3", "dopri5"}) {
    std::vector<std::string> sets = {"vehicle.fuel.fill=5e-4", "vehicle.guidance.turn=null", "simulation.duration_s=60",
                                     std::string("simulation.integrator=") + method};
    if (std::string(method) == "rk4") sets.push_back("simulation.step_s=0.05");
    const Model m = load("default.yaml", sets);
    const SteadyState ss = trim(m);
    const Vehicle& v = m.top.vehicle;
    const double fuel = v.fuel.initial_fill * v.fuel.volume * v.fuel.fuel_density;
    const double t_empty = fuel / (v.propulsion.specific_fuel_consumption * ss.vehicle.power);
    const RunResult r = run_simulation(m, ss.x);
    INFO(method << ": " << r.status.str() << "; predicted empty at " << t_empty << " s");
    REQUIRE(t_empty > 5.0);
    REQUIRE(t_empty < 50.0);
    CHECK(r.status.code == RunStatus::Code::lost_control);
    CHECK(r.status.component == "tow vehicle");
    CHECK(r.status.reason.find("out of fuel") != std::string::npos);
    CHECK(r.status.time == Approx(t_empty).margin(0.01 * t_empty + 0.05));
  }
  // A trace of fuel (1e-12 m^3: 4e-10 kg, gone in about 6 us) ended "diverged" in a step size underflow: error
  // control cannot step across the burn's end on that scale. It is out of fuel where the burn says, within
  // 1 % (the power is the trim's over those microseconds).
  for (const char* method : {"esdirk3", "dopri5"}) {
    const Model m = load("default.yaml", {"vehicle.fuel.volume_m3=1e-12", std::string("simulation.integrator=") + method});
    const SteadyState ss = trim(m);
    const Vehicle& v = m.top.vehicle;
    const double t_empty = v.fuel.initial_fill * v.fuel.volume * v.fuel.fuel_density /
                           (v.propulsion.specific_fuel_consumption * ss.vehicle.power);
    const RunResult r = run_simulation(m, ss.x);
    INFO(method << ": " << r.status.str() << "; predicted empty at " << t_empty << " s");
    CHECK(r.status.code == RunStatus::Code::lost_control);
    CHECK(r.status.reason.find("out of fuel") != std::string::npos);
    CHECK(r.status.time == Approx(t_empty).epsilon(0.01));
  }
  // With the engine stopped and the bags empty, a vehicle at rest is not out of fuel: it floats.
  const RunResult rest = run_from_rest(alone(at_rest({"vehicle.fuel.fill=0", "simulation.duration_s=5"})));
  INFO(rest.status.str());
  CHECK(rest.status.code == RunStatus::Code::ok);
}

TEST_CASE("fuel: BG and the roll period change with the fuel state as the mass properties predict", "[vehicle][mass]") {
  // Bags low in the hull (z = 0.40 m below the centre of buoyancy) so that the fuel state matters; free
  // roll from 2 deg of heel at rest. Roll stiffness K = g m z_G - B_m z_m (mast buoyancy B_m at the centroid
  // z_m of its immersed length, above the origin); the roll mode carries sway and yaw along (no restoring
  // force there), so its inertia is 1 / [(M_lat)^-1]_pp over (v, p, r) of the rigid-body plus added mass.
  // The law needs the mast to pierce the surface in both fuel states: the fixed mass is the estimate's
  // (4 493 kg). The shipped calibration's 4 593 kg leaves the empty vehicle 4.42 m of its 4.5 m mast under
  // water, and at 4 611 kg (a fit with the cable's tangential drag) the mast sinks.
  auto period = [](double fill, double& predicted) {
    const Model m = alone(at_rest({"vehicle.mass.fixed_mass_kg=4493", "vehicle.fuel.fill=" + std::to_string(fill),
                                   "vehicle.fuel.position_m=[0, 0, 0.40]", "vehicle.mass.fixed_cg_m=[0, 0, 0.257]",
                                   "vehicle.mast.x_m=0", "vehicle.tanks.0.position_m=[0, 0, 0.1]",
                                   "vehicle.tanks.1.position_m=[0, 0, 0.1]", "vehicle.tanks.0.fill=1", "simulation.duration_s=30",
                                   "simulation.integrator=rk4", "simulation.step_s=0.005", "output.rate_hz=200"}));
    const Vehicle& v = m.top.vehicle;
    std::vector<double> tanks;
    for (const auto& t : v.tanks) tanks.push_back(t.initial);
    const MassProperties mp = mass_at(m, tanks, fill);
    const Hydrostatic eq = hydrostatic_equilibrium(m, mp);
    const double g = m.env.g, Bm = mp.mass * g - m.env.rho * g * v.hull_volume;
    const double l = Bm / (m.env.rho * g * v.mast.section_area);
    INFO("fuel fill " << fill << ": mast immersion " << l << " m of " << v.mast.height);
    REQUIRE(l > 0.0);
    REQUIRE(l < v.mast.height);
    const double K = g * mp.mass * mp.cg_b.z() - Bm * (v.mast.foot_z - 0.5 * l);
    const Mat6 M = mp.M_rb + v.added_mass + mast_added_mass(v.mast, m.env.rho, l);  // the mast's at this immersion
    const std::array<int, 3> lat = {1, 3, 5};
    Eigen::Matrix3d Ml;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) Ml(a, b) = M(lat[a], lat[b]);
    const double I = 1.0 / Ml.inverse()(1, 1);
    predicted = 2.0 * M_PI * std::sqrt(I / K);
    Eigen::VectorXd x;
    start_at(m, x, eq.depth, eq.pitch, 2.0 * M_PI / 180.0);
    const RunResult r = run_simulation(m, x);
    INFO(r.status.str());
    REQUIRE(r.status.code == RunStatus::Code::ok);
    const std::vector<double>& roll = channel(r, "rmv_roll");
    const std::vector<double>& t = channel(r, "time");
    std::vector<double> up;  // upward zero crossings, linearly interpolated
    for (size_t i = 1; i < roll.size(); ++i)
      if (roll[i - 1] < 0.0 && roll[i] >= 0.0) up.push_back(t[i - 1] + (t[i] - t[i - 1]) * roll[i - 1] / (roll[i - 1] - roll[i]));
    REQUIRE(up.size() >= 4);
    return (up.back() - up.front()) / double(up.size() - 1);
  };
  double pred_empty = 0, pred_full = 0;
  const double t_empty = period(0.0, pred_empty), t_full = period(1.0, pred_full);
  INFO("empty: predicted " << pred_empty << " s, simulated " << t_empty << " s; full: predicted " << pred_full
                           << " s, simulated " << t_full << " s");
  // Full bags hold lighter fuel low down: a higher CG and a smaller BG, and the vehicle floats higher. Empty,
  // it floats with 4.4 m of its mast under water, whose roll added mass (growing with the cube of the
  // immersed length: physics/mast.hpp) makes its period the longer one, 4.07 s against 2.56 s. With the
  // mast's added mass at the nominal immersion (until 2026-12-25) the full vehicle's was the longer one.
  CHECK(pred_empty > pred_full * 1.05);
  // 0.2 %: the quadratic roll damping and the sway drag shift the damped period at 2 deg by less than
  // 1e-4 (measured 1e-4 and 7e-5), and the 200 Hz zero crossings are interpolated to better than 1e-4 s.
  // The ratio of the two periods (a 14 % change) to 0.05 %.
  CHECK(t_empty == Approx(pred_empty).epsilon(0.002));
  CHECK(t_full == Approx(pred_full).epsilon(0.002));
  CHECK(t_full / t_empty == Approx(pred_full / pred_empty).epsilon(5e-4));
}

// The coupled trim starts its Newton iterations at 5 m/s, and the cable behind the vehicle used to be
// trimmed there as a prescribed tow: a depth the wing could not reach at 5 m/s ended the trim as
// infeasible, whatever speed the rpm set point gives. At 1600 rpm (3.0 m/s) 108 m on 150 m of cable is
// within the wing's reach (to 110.5 m; 103.8 m at 5 m/s); 140 m is out of reach at any speed here, and
// the message names the speed the vehicle settled to. The ballast is 4 593 kg (the fit of 2026-12-18). At
// 3 m/s the planes lift little: with the 4 618 kg of the fit of 2026-12-24 the wing-limited towfish's pull
// takes the bow planes past their stall, and until the trim also tried the branch beyond their limit
// ("the coupled trim finds the steady flight past the bow planes' stall") it ended "no steady flight".
TEST_CASE("the coupled trim judges the towfish depth's reach at the speed the tow vehicle settles to",
          "[vehicle][trim]") {
  const Model slow = load("default.yaml", {"cable.length_m=150", "towfish.control.depth_setpoint_m=108",
                                           "vehicle.propulsion.governor.rpm_setpoint=1600",
                                           "vehicle.mass.fixed_mass_kg=4593"});
  const SteadyState s = trim(slow);
  // Near its reach the wing is in its integral limit's rounded corner: the towfish settles short of the
  // set point by the loop's steady error, 2.5 cm here (the test "a towfish loop whose integral cannot ...").
  const Pid& k = slow.bottom.towfish.control.depth;
  CHECK(s.depth == Approx(108.0 - loop_hold(k, s.wing).error).margin(1e-6));
  CHECK(s.depth < 108.0);
  CHECK(s.vehicle.speed == Approx(3.02).margin(0.05));
  CHECK(s.unreachable.empty());
  const Model deep = load("default.yaml", {"cable.length_m=150", "towfish.control.depth_setpoint_m=140",
                                           "vehicle.propulsion.governor.rpm_setpoint=1600",
                                           "vehicle.mass.fixed_mass_kg=4593"});
  try {
    (void)trim(deep);
    FAIL("trim found an equilibrium for 140 m on 150 m of cable");
  } catch (const TrimError& e) {
    const std::string msg = e.what();
    INFO(msg);
    // At the speed the vehicle settles to under this deeper tow: a little below the 108 m tow's.
    const std::string lead = "140.00 m cannot be reached at ";
    const auto at = msg.find(lead);
    REQUIRE(at != std::string::npos);
    const double speed = std::stod(msg.substr(at + lead.size()));
    CHECK(speed < s.vehicle.speed);
    CHECK(speed > s.vehicle.speed - 0.2);
  }
  // 100 kg more ballast: no steady flight is found at 3 m/s, and the message says what the towfish was
  // doing meanwhile.
  const Model heavy = load("default.yaml", {"cable.length_m=150", "towfish.control.depth_setpoint_m=140",
                                            "vehicle.propulsion.governor.rpm_setpoint=1600",
                                            "vehicle.mass.fixed_mass_kg=4693"});
  CHECK_THROWS_WITH(trim(heavy), Catch::Contains("no steady flight of the tow vehicle found at 1600 rpm") &&
                                     Catch::Contains("the towfish's depth was out of reach too (no equilibrium: "
                                                     "depth set point 140.00 m cannot be reached at "));
}

TEST_CASE("the coupled trim warns of planes at their deflection limit", "[vehicle][trim]") {
  // 1600 rpm (3 m/s, where the planes lift little) under a 108 m tow on 150 m: at 4 618 kg the bow planes
  // hold the depth at 21 deg of their 25; 25 kg more ballast takes them to the stop, and the RMV settles
  // at 4.2 m on its mast's buoyancy.
  const std::vector<std::string> slow = {"cable.length_m=150", "towfish.control.depth_setpoint_m=108",
                                         "vehicle.propulsion.governor.rpm_setpoint=1600"};
  std::vector<std::string> within = slow, beyond = slow;
  within.push_back("vehicle.mass.fixed_mass_kg=4618");
  beyond.push_back("vehicle.mass.fixed_mass_kg=4643");
  const SteadyState a = trim(load("default.yaml", within));
  INFO(a.warning);
  CHECK(a.warning.find("deflection limit") == std::string::npos);
  const Model m = load("default.yaml", beyond);
  const SteadyState b = trim(m);
  INFO(b.warning);
  CHECK(b.warning.find("at their deflection limit in the trim: bow_stbd -25.0, bow_port -25.0 deg") != std::string::npos);
  CHECK(b.vehicle.depth > a.vehicle.depth + 0.2);
  const double limit = m.top.vehicle.surfaces[0].actuator.deflection_limit;
  CHECK(std::abs(b.vehicle.deflections[0]) == Approx(limit).epsilon(1e-9));
}

namespace {

// The calibration the two trim tests below were measured with (configs/calibration/trials-1998.yaml of
// 2026-12-24, before the fit kept the level targets' bands): the lengths on the far branch and the wing in
// its integral limit's corner move with the fitted cable drag and ballast, and the tests pin the trim's
// behaviour there, not the calibration.
std::vector<std::string> calibrated_20261224(std::vector<std::string> sets) {
  for (const char* s : {"vehicle.mass.fixed_mass_kg=4618", "cable.loading.normal_drag_coeff=0.6276",
                        "vehicle.hull.axial_drag_coeff=0.2353", "vehicle.control.depth.kp=0.4017",
                        "vehicle.propulsion.propeller.wageningen_b.pitch_ratio=1.033"})
    sets.push_back(s);
  return sets;
}

}  // namespace

TEST_CASE("the coupled trim finds the steady flight past the bow planes' stall, where the mast carries the tow",
          "[vehicle][trim]") {
  // Default tow (100 m, 2 437 rpm) on shorter and shorter cable: the bow planes hold the depth until their
  // stall (22 deg), where their lift is at its maximum. A little shorter, the pre-stall balance is gone and
  // the vehicle runs deeper with the planes at their 25 deg limit, its mast's buoyancy taking the load;
  // shorter still, the towfish cannot reach 100 m. Every length is one or the other: the trim converges or
  // names the towfish's reach, never "no steady flight" (until 2026-12-24 Newton stalled at the lift's
  // maximum for 137 to 140 m, where a run flown into that state settles at its limit, as below).
  for (int length = 134; length <= 146; ++length) {
    const Model m = load("default.yaml", calibrated_20261224({"cable.length_m=" + std::to_string(length)}));
    INFO(length << " m of cable");
    try {
      const SteadyState s = trim(m);
      // At the set point less its loop's steady error: near the reach the wing is in its integral limit's
      // rounded corner (0.18 m at 14.7 deg of the 15).
      CHECK(s.depth == Approx(100.0 - loop_hold(m.bottom.towfish.control.depth, s.wing).error).margin(1e-6));
      // 137 to 140 m: on the far branch, the bow planes at their limit.
      if (length >= 137 && length <= 140)
        CHECK(std::abs(s.vehicle.deflections[0]) == Approx(m.top.vehicle.surfaces[0].actuator.deflection_limit).epsilon(1e-9));
    } catch (const TrimError& e) {
      INFO(e.what());
      CHECK(length < 137);  // from 137 m on, the set point is in reach
      CHECK(std::string(e.what()).find("depth set point 100.00 m cannot be reached") != std::string::npos);
      CHECK(std::string(e.what()).find("no steady flight") == std::string::npos);
    }
  }
  // At 1 600 rpm with 5 060 kg of fixed mass (a 60 m tow on 250 m) the trim also needs the far branch. The
  // run that starts there stays there: it is an equilibrium of the dynamics, not of the trim's iteration
  // alone. (140 m above has its own test: its towfish's wing is in its integral limit's rounded corner.)
  const Model m = load("default.yaml", {"vehicle.propulsion.governor.rpm_setpoint=1600", "towfish.control.depth_setpoint_m=60",
                                        "vehicle.mass.fixed_mass_kg=5060", "vehicle.guidance.turn=null",
                                        "simulation.duration_s=120"});
  const SteadyState s = trim(m);
  INFO(s.warning);
  const double limit = m.top.vehicle.surfaces[0].actuator.deflection_limit;
  CHECK(std::abs(s.vehicle.deflections[0]) == Approx(limit).epsilon(1e-9));
  CHECK(s.vehicle.depth > 4.0);
  CHECK(s.vehicle.depth < m.top.vehicle.mast.height - m.top.vehicle.mast.foot_z);
  const RunResult r = run_simulation(m, s.x);
  INFO(r.status.str());
  REQUIRE(r.status.code == RunStatus::Code::ok);
  // 120 s at 59 kW burn 0.5 kg of fuel, which adds 0.14 kg of weight: 2 mm deeper on the mast (69 kg per m).
  const std::vector<double>& depth = channel(r, "rmv_depth");
  const std::vector<double>& speed = channel(r, "rmv_speed");
  CHECK(*std::max_element(depth.begin(), depth.end()) - s.vehicle.depth < 0.005);
  CHECK(*std::min_element(depth.begin(), depth.end()) - s.vehicle.depth > -0.001);
  CHECK(std::abs(speed.back() - s.vehicle.speed) < 0.001);
  CHECK(std::abs(channel(r, "rmv_deflection_bow_stbd").back()) == Approx(limit).epsilon(1e-6));
}

TEST_CASE("a trim with the mast's top under water is no steady flight, unless the limit allows it", "[vehicle][trim]") {
  // 5 120 kg at 1 600 rpm: the bow planes at their limit cannot hold the vehicle up before its whole mast is
  // under; the balance the trim finds is 6 m deep, with no air for the engine.
  const std::vector<std::string> heavy = {"vehicle.propulsion.governor.rpm_setpoint=1600",
                                          "towfish.control.depth_setpoint_m=60", "vehicle.mass.fixed_mass_kg=5120"};
  CHECK_THROWS_WITH(trim(load("default.yaml", heavy)),
                    Catch::Contains("no steady flight of the tow vehicle with its mast's top above water at 1600 rpm") &&
                        Catch::Contains("beyond vehicle.limits.mast_top_depth_m 0.00"));
  std::vector<std::string> allowed = heavy;
  allowed.push_back("vehicle.limits.mast_top_depth_m=5");
  const Model m = load("default.yaml", allowed);
  const SteadyState s = trim(m);
  CHECK(s.vehicle.depth > m.top.vehicle.mast.height - m.top.vehicle.mast.foot_z);
}

TEST_CASE("a towfish loop whose integral cannot hold the trim command alone trims at its steady error, as the run settles",
          "[vehicle][trim][control]") {
  // The default tow on 140 m of cable needs 14.7 deg of wing, inside the 5 % rounded corner of its integral's
  // 15 deg limit (physics/pid.hpp): there dI/dt = 0 only with a steady error, and the towfish settles 0.18 m
  // above its set point. Until 2026-12-24 the trim put it at the set point, and a run from it drifted 0.18 m
  // in 40 s and lifted the vehicle by 4 cm. Now the trim is where the run stays.
  const Model m = load("default.yaml", calibrated_20261224({"cable.length_m=140", "vehicle.guidance.turn=null", "simulation.duration_s=120"}));
  const SteadyState s = trim(m);
  INFO(s.warning);
  CHECK(s.warning.find("the towfish's depth loop holds its trim command of 14.") != std::string::npos);
  CHECK(s.warning.find("rounded corner") != std::string::npos);
  CHECK(s.depth < 100.0 - 0.1);
  CHECK(s.depth > 100.0 - 0.3);
  const RunResult r = run_simulation(m, s.x);
  INFO(r.status.str());
  REQUIRE(r.status.code == RunStatus::Code::ok);
  // 120 s at 237 kW burn 2.0 kg of fuel, which adds 0.55 kg of weight: 8 mm deeper on the mast (69 kg per
  // m); the towfish follows within its loop.
  for (const auto& [name, start, tol] : {std::tuple{"depth", s.depth, 0.005}, std::tuple{"rmv_depth", s.vehicle.depth, 0.012}}) {
    const std::vector<double>& c = channel(r, name);
    INFO(name << ": trim " << start << ", run " << *std::min_element(c.begin(), c.end()) << " .. "
              << *std::max_element(c.begin(), c.end()));
    CHECK(*std::max_element(c.begin(), c.end()) - start < tol);
    CHECK(start - *std::min_element(c.begin(), c.end()) < tol);
  }
  // Without integral action (ki 0) behind a prescribed tow point: the steady error is the command over kp.
  const Model p = load("prescribed.yaml", {"towfish.control.depth.ki=0", "tow_point.motion=straight", "tow_point.turn=null",
                                          "simulation.duration_s=120"});
  const SteadyState sp = trim(p);
  INFO(sp.warning);
  CHECK(sp.warning.find("without integral (ki 0)") != std::string::npos);
  const Pid& k = p.bottom.towfish.control.depth;
  CHECK(sp.depth == Approx(p.bottom.towfish.control.depth_setpoint - (sp.wing - k.feed_forward) / k.kp).epsilon(1e-9));
  const RunResult rp = run_simulation(p, sp.x);
  INFO(rp.status.str());
  REQUIRE(rp.status.code == RunStatus::Code::ok);
  const std::vector<double>& d = channel(rp, "depth");
  CHECK(*std::max_element(d.begin(), d.end()) - sp.depth < 1e-3);
  CHECK(sp.depth - *std::min_element(d.begin(), d.end()) < 1e-3);
  // No proportional term and an integral limited to 3 deg: no steady error can make up more, so the wing's
  // reach is what the loop can give, and 100 m is out of it.
  const Model q = load("prescribed.yaml", {"towfish.control.depth.kp=0", "towfish.control.depth.integrator_limit_deg=3",
                                          "tow_point.motion=straight", "tow_point.turn=null"});
  CHECK_THROWS_WITH(trim(q), Catch::Contains("depth set point 100.00 m cannot be reached") &&
                                 Catch::Contains("(wing -3.0 to 3.0 deg, what its depth loop, without a proportional "
                                                 "term, can give)"));
  // The same for the tow vehicle's depth loop, without kp and ki: it holds its planes at the feed-forward.
  CHECK_THROWS_WITH(trim(load("default.yaml", {"vehicle.control.depth.kp=0", "vehicle.control.depth.ki=0"})),
                    Catch::Contains("no steady flight of the tow vehicle: its depth loop would need ") &&
                        Catch::Contains("without a proportional term it gives 0.00 to 0.00 deg"));
}
