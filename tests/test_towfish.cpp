// Towfish: actuator step response against its closed form, set-point holding in steady tow, recovery after
// a depth set-point step, hydrostatic equilibrium in still water, and trim that reports no equilibrium.
#include <catch2/catch.hpp>
#include <cmath>

#include "support.hpp"
#include "towsim/physics/actuator.hpp"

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
  double rmax = 0.0, dmax = 0.0;
  for (double r : rates) rmax = std::max(rmax, std::abs(r));
  for (double v : d) dmax = std::max(dmax, v);
  CHECK(rmax <= 20 * kDeg * (1 + 1e-12));
  // The stop acts in the derivative, so a step may cross it by at most rate * h = 3.5e-4 rad; RK4's
  // stages keep it far smaller: allow 1e-5 rad (0.0006 deg).
  CHECK(dmax <= 25 * kDeg + 1e-5);
  // Rate-limited ramp: 0.5 s after the start the deflection is the ramp's 10 deg (less the short spin-up).
  CHECK(d[499] / kDeg == Approx(10.0).margin(0.6));
  CHECK(d.back() / kDeg == Approx(25.0).margin(1e-3));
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
    CHECK(msg.find("the wing reaches") != std::string::npos);
  }
  // A stall angle past which the fins saturate at full wing: trim searches only the balanced wing range.
  const Model stall = load("prescribed.yaml", {"towfish.wing.stall_angle_deg=14.5"});
  CHECK(trim(stall).depth == Approx(100.0).margin(1e-6));
}
