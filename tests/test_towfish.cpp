// Towfish: actuator step response against its closed form, the wing's lift curve through the stall,
// set-point holding in steady tow and through the deepest trials turn, recovery after a depth set-point
// step, hydrostatic equilibrium in still water, and trim that reports no equilibrium.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

#include "support.hpp"
#include "towsim/physics/actuator.hpp"
#include "towsim/physics/lifting_surface.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Integrates one actuator (RK4, 1 ms) from rest toward a step command; returns deflection at each ms.
std::vector<double> actuator_response(const Actuator& a, double cmd, double T, std::vector<double>* rates = nullptr) {
  double d = 0.0, r = 0.0;
  const double h = 1e-3;
  std::vector<double> out;
  auto f = [&](double dd, double rr, double& k1, double& k2) { actuator_derivative(a, cmd, dd, rr, k1, k2); };
  for (int i = 0; i < static_cast<int>(T / h); ++i) {
    double a1, b1, a2, b2, a3, b3, a4, b4;
    f(d, r, a1, b1);
    f(d + 0.5 * h * a1, r + 0.5 * h * b1, a2, b2);
    f(d + 0.5 * h * a2, r + 0.5 * h * b2, a3, b3);
    f(d + h * a3, r + h * b3, a4, b4);
    d += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    r += h / 6 * (b1 + 2 * b2 + 2 * b3 + b4);
    out.push_back(d);
    if (rates) rates->push_back(std::clamp(r, -a.rate_limit, a.rate_limit));
  }
  return out;
}
}  // namespace

TEST_CASE("lift curve: attached law exact below the stall, peak at the stall angle, Viterna-Corrigan past it", "[towfish][stall]") {
  const Model m = load("prescribed.yaml");
  const LiftingSurface& wing = m.bottom.towfish.surfaces[0];  // Aurora's wing: C_La 4.53, A 6, stall 16 deg
  const double as = wing.stall_angle, cla = wing.lift_slope, cd_max = 1.11 + 0.018 * wing.aspect_ratio;
  // Below a_s - 0.03 rad: Whicker & Fehlner exactly (no blend leaks into attached flow).
  for (double a : {0.0, 0.05, 0.1, as - 0.031}) {
    const SurfaceCoefficients c = surface_coefficients(wing, a);
    const double cl = cla * a + wing.crossflow_drag_coeff / wing.aspect_ratio * a * std::abs(a);
    CHECK(c.lift == cl);
    CHECK(c.drag == wing.drag_coeff_zero + cl * cl / (3.14159265358979323846 * wing.oswald * wing.aspect_ratio));
  }
  // The curve rises up to the stall angle and its peak is the attached value there: the old logistic blend
  // into a flat plate peaked 2.3 deg early at C_L 0.78 for a 14 deg stall, so a depth loop holding the wing
  // near its limit ran on a falling lift curve. Sampled every 0.01 deg; the blend may overshoot by 1 %.
  double peak = 0.0, at_peak = 0.0;
  for (double a = 0.0; a < 0.5 * 3.14159265358979323846; a += 0.01 * kDeg) {
    const double cl = surface_coefficients(wing, a).lift;
    if (cl > peak) peak = cl, at_peak = a;
  }
  CHECK(std::abs(at_peak - as) < 0.03);
  CHECK(peak == Approx(cla * as).epsilon(0.01));
  // Past the stall the lift falls gradually (Viterna-Corrigan): at 30 deg still 75 % of the peak for A = 6
  // (a flat plate with C_N = 1.2 sin a, the old law, gives 0.52 against 1.27).
  CHECK(surface_coefficients(wing, 30.0 * kDeg).lift > 0.7 * peak);
  // At 90 deg: no lift, the drag of a plate of aspect ratio A, C_D,max = 1.11 + 0.018 A; continuous there
  // into the reverse-flow plate, which ends at 180 deg with C_L 0 and C_D0.
  const SurfaceCoefficients c90 = surface_coefficients(wing, 0.5 * 3.14159265358979323846);
  CHECK(c90.lift == Approx(0.0).margin(1e-12));
  CHECK(c90.drag == Approx(cd_max).epsilon(1e-12));
  for (double d : {-1e-7, 1e-7}) {
    const SurfaceCoefficients c = surface_coefficients(wing, 0.5 * 3.14159265358979323846 + d);
    CHECK(c.lift == Approx(0.0).margin(1e-6));
    CHECK(c.drag == Approx(cd_max).epsilon(1e-6));
  }
  const SurfaceCoefficients c180 = surface_coefficients(wing, 3.14159265358979323846);
  CHECK(c180.lift == Approx(0.0).margin(1e-12));
  CHECK(c180.drag == Approx(wing.drag_coeff_zero).epsilon(1e-12));
  // Lift odd and drag even in alpha, at every angle.
  for (double a = 0.0; a < 3.14159265358979323846; a += 0.37 * kDeg) {
    const SurfaceCoefficients p = surface_coefficients(wing, a), n = surface_coefficients(wing, -a);
    CHECK(n.lift == -p.lift);
    CHECK(n.drag == p.drag);
  }
}

TEST_CASE("the deepest trials turn (case 10: 120 m on 260 m, 250 m figure 8) keeps the towfish at depth", "[towfish][stall]") {
  // At its slowest the towfish needs the wing near its limit. On the old lift curve, which peaked below the
  // stall angle, it stalled, pitched nose-up and rolled past 60 deg at t = 304 s (lost_control). The trials
  // flew it with a slowest towfish speed of 3.28 m/s.
  const Model m = load("figure8.yaml", {"simulation.duration_s=620", "vehicle.guidance.figure8.leg_length_m=400",
                                        "towfish.control.depth_setpoint_m=120", "cable.length_m=260", "cable.links=52",
                                        "vehicle.propulsion.governor.rpm_setpoint=2637"});
  const RunResult r = run_simulation(m, trim(m).x);
  INFO(r.status.str());
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const auto& depth = channel(r, "depth");
  const auto& roll = channel(r, "roll");
  const auto [dmin, dmax] = std::minmax_element(depth.begin(), depth.end());
  // Bounds: the depth loop holds 120 m within 3 m and the roll within 5 deg through both circles.
  CHECK(*dmin > 117.0);
  CHECK(*dmax < 123.0);
  double roll_max = 0.0;
  for (double p : roll) roll_max = std::max(roll_max, std::abs(p));
  CHECK(roll_max < 5.0 * kDeg);
}

TEST_CASE("actuator step response matches the second-order closed form", "[towfish][actuator]") {
  Actuator a{8.0, 0.6, 10.0, 0.5};  // rate limit far away
  const double cmd = 0.05;
  const auto d = actuator_response(a, cmd, 2.0);
  const double wd = a.natural_frequency * std::sqrt(1 - a.damping * a.damping);
  for (int i = 9; i < 2000; i += 50) {
    const double t = (i + 1) * 1e-3;
    const double exact = cmd * (1 - std::exp(-a.damping * a.natural_frequency * t) *
                                        (std::cos(wd * t) + a.damping / std::sqrt(1 - a.damping * a.damping) * std::sin(wd * t)));
    CHECK(d[i] == Approx(exact).margin(1e-9));
  }
}

TEST_CASE("actuator respects its rate and deflection limits", "[towfish][actuator]") {
  Actuator a{8.0, 0.8, 20 * kDeg, 25 * kDeg};
  std::vector<double> rates;
  const auto d = actuator_response(a, 40 * kDeg, 3.0, &rates);  // command beyond the stop
  double rmax = 0.0, dmax = 0.0, smax = 0.0;
  for (double r : rates) rmax = std::max(rmax, std::abs(r));
  for (double v : d) {
    dmax = std::max(dmax, v);
    smax = std::max(smax, surface_deflection(a, v));
  }
  CHECK(rmax <= 20 * kDeg * (1 + 1e-12));
  // The surface never passes its stop; the servo behind it overshoots the clamped command as a second-order
  // servo arriving at its rate limit does, by 0.0912 deg here (measured; 4.6 ms of travel at the rate
  // limit, so the surface leaves its stop that much later when the command turns). Allowed: 0.15 deg.
  CHECK(smax == 25 * kDeg);
  CHECK(dmax > 25 * kDeg);
  CHECK(dmax <= 25.15 * kDeg);
  // Rate-limited ramp: 0.5 s after the start the deflection is the ramp's 10 deg (less the short spin-up).
  CHECK(d[499] / kDeg == Approx(10.0).margin(0.6));
  CHECK(d.back() / kDeg == Approx(25.0).margin(1e-3));
}

TEST_CASE("the actuator's derivative is continuous in its state, at its stops and its rate limit too", "[towfish][actuator]") {
  // An implicit stage cannot straddle a jump of f: a rate held at zero at a stop or at the rate limit made
  // esdirk3's steps collapse wherever the surfaces saturated. Lipschitz bound of f over the state:
  // wn^2 + (2 zeta + 4) wn + 1 = 64 + 44.8 + 1 (the 1 of d(delta)/d(rate)); asked below 120 across every
  // kink, with differences of 1e-9 (a jump of f would give a quotient of order 1e8).
  const Actuator a{8.0, 0.8, 20 * kDeg, 25 * kDeg};
  const double h = 1e-9, L = 120.0;
  for (double cmd : {-40 * kDeg, 0.0, 10 * kDeg, 40 * kDeg})
    for (double delta : {-25 * kDeg, -25 * kDeg + 1e-10, 0.0, 25 * kDeg - 1e-10, 25 * kDeg, 25.05 * kDeg})
      for (double rate : {-20 * kDeg, -20 * kDeg - 1e-10, 0.0, 20 * kDeg - 1e-10, 20 * kDeg, 21 * kDeg})
        for (int dir = 0; dir < 2; ++dir)
          for (double sgn : {-1.0, 1.0}) {
            double d0, r0, d1, r1;
            actuator_derivative(a, cmd, delta, rate, d0, r0);
            actuator_derivative(a, cmd, delta + (dir == 0 ? sgn * h : 0.0), rate + (dir == 1 ? sgn * h : 0.0), d1, r1);
            INFO("cmd " << cmd << " delta " << delta << " rate " << rate << " dir " << dir << " sign " << sgn);
            CHECK(std::abs(d1 - d0) <= L * h);
            CHECK(std::abs(r1 - r0) <= L * h);
          }
}

TEST_CASE("towfish holds depth, pitch and roll set points in steady tow", "[towfish]") {
  const Model m = load("prescribed.yaml", {"tow_point.motion=straight", "simulation.duration_s=120"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  double dz = 0, dth = 0, dph = 0;
  for (std::size_t i = 0; i < r.history.samples(); ++i) {
    dz = std::max(dz, std::abs(channel(r, "depth")[i] - 100.0));
    dth = std::max(dth, std::abs(channel(r, "pitch")[i]));
    dph = std::max(dph, std::abs(channel(r, "roll")[i]));
  }
  // Started in trim, nothing excites it: departures are integration noise.
  CHECK(dz < 1e-3);
  CHECK(dth < 1e-4);
  CHECK(dph < 1e-6);
}

TEST_CASE("towfish recovers after a depth set-point step", "[towfish]") {
  // Trim at 100 m, then the set point moves to 90 m at t = 0.
  Model m = load("prescribed.yaml", {"tow_point.motion=straight", "simulation.duration_s=300"});
  const Eigen::VectorXd x0 = initial_state(m);
  m.bottom.towfish.control.depth_setpoint = 90.0;
  const RunResult r = run_simulation(m, x0);
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const auto& z = channel(r, "depth");
  const auto& th = channel(r, "pitch");
  CHECK(z.back() == Approx(90.0).margin(0.3));
  double thmax = 0.0;
  for (double v : th) thmax = std::max(thmax, std::abs(v));
  CHECK(thmax < 5 * kDeg);  // pitch held through the manoeuvre
}

TEST_CASE("towfish in still water hangs in hydrostatic equilibrium", "[towfish]") {
  // No flow, autopilot off: the towfish hangs below the vertical cable; the tow point carries the cable's
  // wet weight plus the towfish's (m g - rho g V), and the body settles level under its tow point.
  const Model m = load("prescribed.yaml", {"tow_point.motion=straight", "tow_point.speed_kn=0", "towfish.control.enabled=false",
                                        "initial.shape=straight", "initial.angle_deg=90", "simulation.duration_s=300"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const Towfish& f = m.bottom.towfish;
  const double wet = f.mass * m.env.g - m.env.rho * m.env.g * f.displaced_volume;
  const double expect = m.cable.wet_weight_per_length * m.cable.scope() + wet;
  CHECK(channel(r, "tension_top").back() == Approx(expect).epsilon(2e-3));
  CHECK(channel(r, "tension_bottom").back() == Approx(wet).epsilon(1e-2));
  // Moments about the tow point of weight (at the CG) and buoyancy (at the origin) balance when
  // tan(theta) = (W - B) x_tp / (W z_g - (W - B) z_tp). The lightly damped pitch pendulum still swings
  // by a few mrad at 300 s, so compare its mean over the last 100 s (many periods) within 1 mrad.
  const double W = f.mass * m.env.g, net = wet;
  const double theta = std::atan(net * f.tow_point_b.x() / (W * f.cg_b.z() - net * f.tow_point_b.z()));
  const auto& pitch = channel(r, "pitch");
  double mean = 0.0;
  for (std::size_t i = pitch.size() - 1000; i < pitch.size(); ++i) mean += pitch[i] / 1000.0;
  CHECK(mean == Approx(theta).margin(1e-3));
  CHECK(std::abs(channel(r, "roll").back()) < 1e-3);
  CHECK(channel(r, "layback").back() < 0.5);
}

TEST_CASE("trim reports a depth set point it cannot reach", "[towfish][trim]") {
  const Model m = load("prescribed.yaml", {"towfish.control.depth_setpoint_m=240"});
  try {
    (void)trim(m);
    FAIL("trim found an equilibrium for 240 m on 250 m of cable");
  } catch (const TrimError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("240.00 m cannot be reached") != std::string::npos);
    // From the surface (full up-lift would hold it above the water, which the model does not represent)
    // to the reach it names, which is the reach: 3 m shallower is held, 1 m deeper cannot be trimmed, and a
    // set point just past it that trims (the loop's rounded corner leaves a steady error) stays above it.
    const std::string says = "the wing holds the towfish between the surface and ";
    const std::size_t at = msg.find(says);
    REQUIRE(at != std::string::npos);
    const double reach = std::stod(msg.substr(at + says.size()));
    CHECK(reach > 100.0);
    CHECK(reach < 240.0);
    const auto with_depth = [&](double z) { return load("prescribed.yaml", {"towfish.control.depth_setpoint_m=" + std::to_string(z)}); };
    CHECK(trim(with_depth(reach - 3.0)).depth == Approx(reach - 3.0).margin(0.05));
    CHECK_THROWS_AS(trim(with_depth(reach + 1.0)), TrimError);
    try {
      CHECK(trim(with_depth(reach + 0.1)).depth <= reach + 0.01);
    } catch (const TrimError&) {
    }
  }
  // A tow point at rest in still water: no flow for the wing and fins, which the message says (it said that
  // the fins could not balance pitch).
  try {
    (void)trim(load("prescribed.yaml", {"tow_point.motion=straight", "tow_point.turn=null", "tow_point.speed_kn=0"}));
    FAIL("trim found a steady tow at rest");
  } catch (const TrimError& e) {
    CHECK_THAT(e.what(), Catch::Contains("does not move through the water"));
  }
  // A stall angle past which the fins saturate at full wing: trim searches only the balanced wing range.
  const Model stall = load("prescribed.yaml", {"towfish.wing.stall_angle_deg=14.5"});
  CHECK(trim(stall).depth == Approx(100.0).margin(1e-6));
}
