// Cable oracles of ../shared/design/ORACLES.md, sections 1 to 3, on the shipped configs/oracles/ cases.
#include <catch2/catch.hpp>
#include <cmath>

#include "support.hpp"
#include "towsim/coupling/derivative.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
// ORACLES.md 1, U = 3.084 m/s
constexpr double kTop = 12113.22, kT0 = 6874.38, kPhiTop = 15.12, kLayback = 928.16, kDepth = 329.44;
}  // namespace

TEST_CASE("steady towed cable: trim matches the continuous solution", "[oracle][cable]") {
  const Model m = load("oracles/steady_tow_1000m.yaml");
  const SteadyState s = trim(m);
  // Tolerances of ORACLES.md: 0.1 % on tension, 0.5 % on layback and depth (100 links of 10 m; the
  // lumped model differs from the continuous cable at O(L_k^2), measured 0.01 %).
  CHECK(s.tension_top == Approx(kTop).epsilon(1e-3));
  CHECK(s.tension_bottom == Approx(kT0).epsilon(1e-3));
  CHECK(s.layback == Approx(kLayback).epsilon(5e-3));
  CHECK(s.depth == Approx(kDepth).epsilon(5e-3));
  CHECK(s.top_angle / kDeg == Approx(kPhiTop).margin(0.05));
  // The trim is an equilibrium of the dynamic model: joint accelerations vanish.
  Scratch sc(m);
  Eigen::VectorXd xd(m.layout.size);
  calc_derivative(m, 0.0, s.x, sc, xd);
  double amax = 0.0;
  for (int j = 1; j <= m.layout.free_joints; ++j) amax = std::max(amax, xd.segment<3>(m.layout.joint(j) + 3).norm());
  CHECK(amax < 1e-6);
  CHECK(sc.tow_force_n.norm() == Approx(s.tension_top).epsilon(1e-9));
}

TEST_CASE("steady towed cable: a dynamic run from a perturbed start settles on the oracle", "[oracle][cable]") {
  // Start straight at 30 deg (far from the 15 deg / 76 deg curved shape) and let drag settle it.
  const Model m = load("oracles/steady_tow_1000m.yaml",
                       {"initial.shape=straight", "initial.angle_deg=30", "simulation.duration_s=900",
                        "simulation.step_s=0.03", "output.rate_hz=0.1"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const auto& top = channel(r, "tension_top");
  const auto& depth = channel(r, "depth");
  const auto& layback = channel(r, "layback");
  CHECK(top.back() == Approx(kTop).epsilon(1e-3));
  CHECK(depth.back() == Approx(kDepth).epsilon(5e-3));
  CHECK(layback.back() == Approx(kLayback).epsilon(5e-3));
  CHECK(r.max_drift < 1e-4);
}

TEST_CASE("critical angle of a cable with no body", "[oracle][cable]") {
  const Model m = load("oracles/critical_angle.yaml");
  const SteadyState s = trim(m);
  // cos(phi_c) = (-r + sqrt(r^2 + 4)) / 2, r = w / R
  const double R = 0.5 * 1025 * 1.5 * 0.0173 * 3.084 * 3.084, r = 8.89 / R;
  const double phi_c = std::acos((-r + std::sqrt(r * r + 4)) / 2);
  CHECK(phi_c / kDeg == Approx(15.10).margin(0.01));
  // Away from the free end every link lies at phi_c (the free end's half link bends it slightly).
  const double F = 0.5 * 1025 * 0.01 * 3.14159265358979 * 0.0173 * 3.084 * 3.084;
  CHECK(s.top_angle / kDeg == Approx(phi_c / kDeg).margin(0.02));
  CHECK(s.tension_top == Approx(1000 * (8.89 * std::sin(phi_c) + F * std::cos(phi_c) * std::cos(phi_c))).epsilon(1e-3));
  CHECK(s.depth == Approx(1000 * std::sin(phi_c)).epsilon(2e-3));
}

TEST_CASE("vertical hang in still water: T_top = W_b + w L exactly", "[oracle][cable]") {
  const Model m = load("oracles/vertical_hang.yaml");
  const SteadyState s = trim(m);
  CHECK(s.tension_top == Approx(6686.35 + 8.89 * 1000).epsilon(1e-12));
  CHECK(s.depth == Approx(1000.0).epsilon(1e-12));
  // Released from 80 deg, drag brings the pendulum to rest hanging straight down.
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  CHECK(channel(r, "tension_top").back() == Approx(6686.35 + 8890.0).epsilon(2e-3));
  CHECK(channel(r, "layback").back() < 5.0);
}

TEST_CASE("inextensible catenary between two fixed points", "[oracle][cable]") {
  const Model m = load("oracles/catenary.yaml");
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  // Solve the catenary through (0, 0) and (160, 40) with length 200 for H and V_A (Newton, 2-D).
  const double w = 8.89, Ltot = 200, X = 160, Z = 40;
  double H = 1000, VA = -500;  // V_A < 0: the low point lies between the ends
  for (int it = 0; it < 100; ++it) {
    auto res = [&](double h, double va, double& fx, double& fz) {
      const double vb = va + w * Ltot;
      fx = h / w * (std::asinh(vb / h) - std::asinh(va / h)) - X;
      fz = h / w * (std::sqrt(1 + vb * vb / (h * h)) - std::sqrt(1 + va * va / (h * h))) - Z;
    };
    double fx, fz, fx1, fz1, fx2, fz2;
    res(H, VA, fx, fz);
    res(H * (1 + 1e-7), VA, fx1, fz1);
    res(H, VA + 1e-4, fx2, fz2);
    const double a = (fx1 - fx) / (H * 1e-7), b = (fx2 - fx) / 1e-4, c = (fz1 - fz) / (H * 1e-7), d = (fz2 - fz) / 1e-4;
    const double det = a * d - b * c;
    H -= (d * fx - b * fz) / det;
    VA -= (-c * fx + a * fz) / det;
  }
  // The tension at the upper (tow point) end in the model is the cable's force on the tow point.
  const double VB = VA + w * Ltot;
  const double T_top = std::hypot(H, VB);
  // With 100 links of 2 m the lumped chain matches the continuous catenary to O((L_k/scope)^2) ~ 1e-4;
  // 0.2 % leaves room for the drag-damped settling (the remaining motion after 400 s).
  CHECK(channel(r, "tension_top").back() == Approx(T_top).epsilon(2e-3));
  CHECK(r.max_drift < 1e-4);
}

// The arc the fixed-end cable starts from: exact link lengths and both ends in place, also for a span
// short against the scope, where the arc is more than a half circle (200 m of cable over a chord of
// 108 m, shorter than the half circle's 127 m). Until 2026-12-18 only arcs under a half circle were
// built, and such a cable started 7.8 m off its anchor ("diverged at t = 0 s").
TEST_CASE("the initial arc of a cable fixed at both ends keeps its links and ends, past a half circle",
          "[oracle][cable]") {
  for (const double x_anchor : {160.0, 100.0, 20.0, 0.0}) {
    const Model m = load("oracles/catenary.yaml", {"end_body.fixed.position_m.0=" + std::to_string(x_anchor),
                                                   "simulation.duration_s=2"});
    const Eigen::VectorXd x = initial_state(m);
    INFO("anchor x " << x_anchor << " m");
    CHECK(link_drift(m, 0.0, x) < 1e-9);
    const RunResult r = run_simulation(m, x);
    CHECK(r.status.code == RunStatus::Code::ok);
    CHECK(r.max_drift < 1e-4);
  }
}

TEST_CASE("top tension converges as the links are refined", "[oracle][cable][convergence]") {
  std::vector<double> err;
  for (int n : {10, 20, 40, 80}) {
    const Model m = load("oracles/steady_tow_1000m.yaml", {"cable.links=" + std::to_string(n)});
    err.push_back(std::abs(trim(m).tension_top - kTop));
  }
  // Lumping is second order in the link length: each halving cuts the error about four times
  // (the oracle's 0.01 N rounding limits the finest ratio, so ask for > 2.5 on the coarse pairs).
  CHECK(err[0] / err[1] > 2.5);
  CHECK(err[1] / err[2] > 2.5);
  CHECK(err[3] < err[2]);
  CHECK(err[3] / kTop < 1e-3);
}
