// Linear stability of a run's initial state (run/stability.hpp) and esdirk3's steps that resolve it.
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <complex>

#include "support.hpp"
#include "towsim/coupling/derivative.hpp"
#include "towsim/coupling/scratch.hpp"
#include "towsim/model/number_text.hpp"
#include "towsim/physics/towfish_control.hpp"
#include "towsim/run/run.hpp"
#include "towsim/run/summary.hpp"
#include "towsim/run/stability.hpp"
#include "towsim/trim/trim.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;

namespace {

// The Aurora behind a prescribed tow point in a straight tow, its fin loops without their gain schedule:
// stable at 10 kn and unstable from 12 kn (the fins' lift grows as U^2). These tests use that instability
// as their oracle; the shipped, scheduled loops are stable at any speed (the test below).
Model straight_tow(double speed_kn, std::vector<std::string> more = {}) {
  more.push_back("towfish.control.gain_schedule=null");
  more.push_back("tow_point.motion=straight");
  more.push_back("tow_point.speed_kn=" + std::to_string(speed_kn));
  return load("prescribed.yaml", more);
}

// J = df/dx by central differences of calc_derivative, dense.
Eigen::MatrixXd dense_jacobian(const Model& m, const Eigen::VectorXd& x) {
  const int n = m.layout.size;
  Scratch s(m);
  Eigen::MatrixXd J(n, n);
  Eigen::VectorXd xp = x, fp(n), fm(n);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    xp[j] = x[j] + h;
    calc_derivative(m, 0.0, xp, s, fp);
    xp[j] = x[j] - h;
    calc_derivative(m, 0.0, xp, s, fm);
    xp[j] = x[j];
    J.col(j) = (fp - fm) / (2.0 * h);
  }
  return J;
}

// The trim with the top fin's servo rate disturbed by 1e-7 rad/s.
Eigen::VectorXd disturbed_trim(const Model& m) {
  Eigen::VectorXd x0 = initial_state(m);
  for (int i = 0; i < m.layout.bottom.surfaces; ++i)
    if (m.bottom.towfish.surfaces[i].name == "fin_top") x0[m.layout.bottom.actuator(i) + 1] += 1e-7;
  return x0;
}

// The top fin's largest swings in [4, 6] s and [10, 12] s, and over the whole run.
struct Swings {
  double early = 0.0, late = 0.0, biggest = 0.0;
  double growth_rate() const { return std::log(late / early) / 6.0; }
};
Swings fin_swings(const RunResult& r) {
  const auto& t = channel(r, "time");
  const auto& d = channel(r, "deflection_fin_top");
  Swings s;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= 4.0 && t[i] <= 6.0) s.early = std::max(s.early, std::abs(d[i]));
    if (t[i] >= 10.0 && t[i] <= 12.0) s.late = std::max(s.late, std::abs(d[i]));
    s.biggest = std::max(s.biggest, std::abs(d[i]));
  }
  return s;
}

}  // namespace

TEST_CASE("esdirk3's stability function is exp(z) to third order and vanishes at infinity", "[stability][implicit]") {
  // Third order: R(z) - e^z = O(z^4). At z = 0.01 e^{i phi} the difference is below 1e-8 (|z|^4 = 1e-8 with
  // an error constant below 1); L-stable: R(-1e8) within 1e-6 of 0.
  for (double phi = 0.0; phi < 6.3; phi += 0.5) {
    const std::complex<double> z = 0.01 * std::polar(1.0, phi);
    CHECK(std::abs(Esdirk32::amplification(z) - std::exp(z)) < 1e-8);
  }
  CHECK(std::abs(Esdirk32::amplification({-1e8, 0.0})) < 1e-6);
  // It damps an unstable mode at large h lambda (|R| < 1 with Re z = 5); the resolving step restores the
  // growth per step within 10 %.
  const std::complex<double> lambda(0.76, 9.23);
  CHECK(std::abs(Esdirk32::amplification(5.0 * lambda)) < 1.0);
  const double h = Esdirk32::resolving_step(lambda, 5.0);
  CHECK(h < 0.2);
  CHECK(h > 0.01);
  CHECK(std::abs(std::log(std::abs(Esdirk32::amplification(h * lambda))) - h * lambda.real()) <= 0.1 * h * lambda.real());
}

TEST_CASE("the initial state's unstable modes are the dense Jacobian's eigenvalues with positive real part",
          "[stability]") {
  // Oracle: the eigenvalues of the dense finite-difference Jacobian (Eigen's QR algorithm) of a short cable
  // (8 links) behind the tow point at 16 kn and at 10 kn. The Cayley-Arnoldi growth rate and frequency
  // within 1e-3 of the dense solver's rightmost eigenvalue (the Ritz residual tolerance); at 10 kn none.
  for (double kn : {16.0, 10.0}) {
    const Model m = straight_tow(kn, {"cable.links=8"});
    const Eigen::VectorXd x0 = initial_state(m);
    Eigen::EigenSolver<Eigen::MatrixXd> es(dense_jacobian(m, x0), false);
    REQUIRE(es.info() == Eigen::Success);
    std::complex<double> right(-1e9, 0.0);
    for (int i = 0; i < es.eigenvalues().size(); ++i) {
      const std::complex<double> l = es.eigenvalues()[i];
      if (l.real() > right.real() && l.imag() >= 0.0 && std::abs(l) > 1e-3) right = l;  // the symmetries' zeros aside
    }
    const StabilityReport r = linear_stability(m, 0.0, x0);
    REQUIRE(r.computed);
    INFO(kn << " kn: dense rightmost " << right << ", " << r.text());
    if (kn == 10.0) {
      CHECK(right.real() < 0.0);
      CHECK(r.unstable.empty());
    } else {
      REQUIRE(right.real() > 0.1);
      REQUIRE(r.unstable.size() == 1);
      CHECK(r.unstable[0].lambda.real() == Approx(right.real()).epsilon(1e-3));
      CHECK(r.unstable[0].lambda.imag() == Approx(right.imag()).epsilon(1e-3));
      CHECK(r.unstable[0].component.rfind("towfish", 0) == 0);
    }
  }
}

TEST_CASE("a run grows a small disturbance of its unstable trim at the predicted rate", "[stability]") {
  // The nonlinear run against the linear analysis: RK4 at 5 ms (resolves the 0.68 s period with 136 steps a
  // cycle) from the trimmed 16 kn tow with the top fin's servo rate disturbed by 1e-7 rad/s. Between
  // t = 4 s and 12 s the fin's deflection stays below 1e-3 rad (linear), and the ratio of the largest
  // swings in the windows [10, 12] and [4, 6] s grows as exp(6 s * growth rate): within 5 %, for the
  // other modes' share of the disturbance, which decays over the first seconds.
  const Model m = straight_tow(16.0, {"simulation.integrator=rk4", "simulation.step_s=0.005",
                                      "simulation.duration_s=12", "output.rate_hz=200"});
  const StabilityReport rep = linear_stability(m, 0.0, initial_state(m));
  REQUIRE(rep.unstable.size() == 1);
  const double sigma = rep.unstable[0].lambda.real();
  const RunResult r = run_simulation(m, disturbed_trim(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const Swings sw = fin_swings(r);
  INFO("growth rate " << sigma << " 1/s; swings " << sw.early << " and " << sw.late << " rad");
  CHECK(sw.biggest < 1e-3);
  CHECK(sw.growth_rate() == Approx(sigma).epsilon(0.05));
}

TEST_CASE("esdirk3 resolves the unstable mode of its initial state rather than damping it", "[stability][implicit]") {
  // At its default steps (up to max_step_s, 5 s) esdirk3 damped the 16 kn tow's growing fin mode (an
  // L-stable method does, once h times the growth rate is large) and flew a calm straight tow where RK4 saw
  // the oscillation grow. The run now bounds its steps by the mode (Esdirk32::resolving_step: 0.075 s
  // here), records the mode as an event at t = 0 and in the summary, and the disturbance of the test above
  // grows at the predicted rate within 15 % (the 10 % per step that the bound allows, and the output's
  // cubic interpolation between steps).
  const Model m = straight_tow(16.0, {"simulation.duration_s=12", "output.rate_hz=200"});
  const RunResult r = run_simulation(m, disturbed_trim(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  REQUIRE(r.stability.unstable.size() == 1);
  const double sigma = r.stability.unstable[0].lambda.real();
  CHECK(r.stats.max_step <= Esdirk32::resolving_step(r.stability.unstable[0].lambda, m.sim.max_step) * (1 + 1e-12));
  REQUIRE(!r.events.empty());
  CHECK(r.events[0].kind == "unstable_mode");
  CHECK(r.events[0].time == 0.0);
  const CaseSummary cs = summarize(m, r);
  const auto& q = summary_quantities();
  for (std::size_t i = 0; i < q.size(); ++i)
    if (q[i].name == "unstable_growth_rate") CHECK(cs.values[i] == sigma);
  const Swings sw = fin_swings(r);
  INFO("growth rate " << sigma << " 1/s; swings " << sw.early << " and " << sw.late << " rad, " << r.stats.accepted << " steps");
  CHECK(sw.growth_rate() == Approx(sigma).epsilon(0.15));
}

TEST_CASE("the shipped default runs start from stable trims", "[stability]") {
  // The coupled default (tow vehicle, 50 links, towfish) and the prescribed tow at 10 kn: no mode grows
  // faster than the report's threshold (0.01 1/s), so their steps are not held down.
  for (const char* cfg : {"default.yaml", "prescribed.yaml"}) {
    const Model m = load(cfg);
    const StabilityReport r = linear_stability(m, 0.0, initial_state(m));
    INFO(cfg << ": " << r.text());
    CHECK(r.computed);
    CHECK(r.unstable.empty());
  }
}

TEST_CASE("the fin loops' gain schedule keeps the towfish stable at any tow speed, and is 1 up to its speed",
          "[stability][control]") {
  // The factor: 1 up to the schedule speed (max_factor 1: never above the gains' design values), then
  // (u0 / u)^2 (the fins' moment per unit of error held at its value at u0), continuous through u0.
  const Model shipped = load("prescribed.yaml");
  const TowfishControl& c = shipped.bottom.towfish.control;
  REQUIRE(c.schedule_speed == Approx(5.14));
  for (double u : {0.5, 3.0, 5.0}) CHECK(fin_gain_factor(c, u) == 1.0);
  for (double u : {6.0, 8.0, 12.0}) CHECK(fin_gain_factor(c, u) == Approx(std::pow(5.14 / u, 2)).epsilon(1e-12));
  CHECK(std::abs(fin_gain_factor(c, 5.14 * (1 + 1e-9)) - fin_gain_factor(c, 5.14 * (1 - 1e-9))) < 1e-6);
  // The linear analysis of the trimmed straight tow (oracle of the test above: the unscheduled loops are
  // unstable from 12 kn, a roll limit cycle of 12 deg peak to peak at 14.4 kn): with the schedule, no mode
  // grows from 8 to 24 kn, and each trim is an equilibrium of the scheduled loops (|x_dot| of the towfish's
  // velocity block below 1e-6 of the speed, as for any trim).
  for (double kn : {8.0, 12.0, 14.4, 16.0, 20.0, 24.0}) {
    const Model m = load("prescribed.yaml", {"tow_point.motion=straight", "tow_point.speed_kn=" + std::to_string(kn)});
    const Eigen::VectorXd x0 = initial_state(m);
    const StabilityReport r = linear_stability(m, 0.0, x0);
    INFO(kn << " kn: " << r.text());
    CHECK(r.computed);
    CHECK(r.unstable.empty());
    Scratch s(m);
    Eigen::VectorXd xd(m.layout.size);
    calc_derivative(m, 0.0, x0, s, xd);
    CHECK(xd.segment<6>(m.layout.bottom.pose + 7).norm() < 1e-6 * kn * 0.5144);
  }
}

TEST_CASE("a Ritz pair that the equations do not satisfy is no mode: fine cables trim stable", "[stability]") {
  // The coupled default on 2 000 and 3 000 links (0.125 and 0.083 m): the Arnoldi iteration on the Newton
  // matrix found converged Ritz pairs of 3 to 6 1/s in the cable's lower joints, which no run grew (a
  // dopri5 run on 2 000 links through the turn matches 50 links to 4 digits). Checked against J v of the
  // equations themselves their residual |J v - lambda v| / |lambda v| is 1.2 to 2.3; a real mode's is 1e-4
  // (the unscheduled 12 to 16 kn towfish modes, still reported: the test above).
  for (int links : {2000, 3000}) {
    const Model m = load("default.yaml", {"cable.links=" + std::to_string(links)});
    const StabilityReport r = linear_stability(m, 0.0, initial_state(m));
    INFO(links << " links: " << r.text());
    CHECK(r.computed);
    CHECK(r.unstable.empty());
  }
}

// A cable between point ends is not analysed (no control loop to grow; a long bare cable under RK4 would
// build a Newton matrix only for this): the report says why, its growth rate is NaN, and a run keeps its
// step bound.
TEST_CASE("a cable without a body is not analysed, and the report says why", "[stability]") {
  const Model m = load("oracles/steady_tow_1000m.yaml", {"cable.links=12", "simulation.duration_s=20"});
  const StabilityReport direct = linear_stability(m, 0.0, initial_state(m));
  CHECK_FALSE(direct.computed);
  CHECK(direct.note == "no tow vehicle or towfish");
  CHECK(std::isnan(direct.growth_rate()));
  const RunResult r = run_simulation(m, initial_state(m));
  CHECK_FALSE(r.stability.computed);
  CHECK(r.stability.note == direct.note);
  CHECK(r.stability_step_bound == m.sim.max_step);
}

TEST_CASE("simulation.resolve_unstable_modes: false keeps esdirk3's steps free and the report", "[stability][implicit]") {
  // For a study whose unstable modes are known not to matter (the default study's 16 weakly unstable trims
  // cost it 1.8 times its time): the mode is still reported, the steps are not held.
  const Model m = straight_tow(16.0, {"simulation.duration_s=60", "simulation.resolve_unstable_modes=false"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  REQUIRE(r.stability.unstable.size() == 1);
  CHECK(r.stats.max_step > 1.0);
  CHECK(r.stability_step_bound == m.sim.max_step);
  // The key is esdirk3's alone.
  CHECK_THROWS_WITH(straight_tow(16.0, {"simulation.integrator=rk4", "simulation.resolve_unstable_modes=false"}),
                    Catch::Contains("used by integrator: esdirk3 only"));
}

TEST_CASE("towsim check names an unstable trim and counts the steps that resolve it", "[stability][cli]") {
  // The size estimate took esdirk3's typical step (215 steps, 0.07 s for the 16 kn circle, which takes
  // 8 773 steps): it now trims, finds the mode and counts duration_s / the resolving step (about 0.07 s).
  // The expected step and count come from the same analysis run here, so that a recalibration, which moves
  // the mode's growth rate, does not move the test.
  const Model m = load("prescribed.yaml", {"tow_point.speed_kn=16", "tow_point.turn.diameter_m=50", "towfish.control.gain_schedule=null"});
  const StabilityReport rep = linear_stability(m, 0.0, initial_state(m));
  REQUIRE(!rep.unstable.empty());
  const double h = rep.step_bound(m.sim.max_step);
  // The mode doubles in about 0.9 s with a period of about 0.67 s; its resolving step is about 0.07 s.
  CHECK(h > 0.03);
  CHECK(h < 0.15);
  char held[32];
  std::snprintf(held, sizeof held, "estimate %.3g steps", m.sim.duration / h);
  const auto r = towsim::test::towsim_cli(std::string("check ") + TOWSIM_CONFIG_DIR +
                                          "/prescribed.yaml --set tow_point.speed_kn=16 --set tow_point.turn.diameter_m=50"
                                          " --set towfish.control.gain_schedule=null");
  INFO(r.out);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("initial state: unstable mode in towfish") &&
                        Catch::Contains("esdirk3's steps held at or below " + number_text(h) + " s") &&
                        Catch::Contains(held));
  const auto calm = towsim::test::towsim_cli(std::string("check ") + TOWSIM_CONFIG_DIR + "/default.yaml");
  CHECK(calm.code == 0);
  CHECK_THAT(calm.out, !Catch::Contains("initial state"));
}
