// The implicit integrator (esdirk3) and its O(N) Newton matrix: the banded augmented solve against the
// dense Jacobian of the ODE, the ESDIRK's order on closed-form ODEs, and the coupled runs' error against
// tight-tolerance references as the tolerance shrinks.
#include <catch2/catch.hpp>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "support.hpp"
#include "towsim/coupling/derivative.hpp"
#include "towsim/coupling/newton_matrix.hpp"
#include "towsim/integrate/band_lu.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/integrate/ode.hpp"
#include "towsim/config/estimate.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;

namespace {

// A linear ODE x' = A x with the exact Jacobian, solved densely: the integrator's contract on its own.
struct Linear : OdeSystem {
  Eigen::MatrixXd A;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  explicit Linear(Eigen::MatrixXd a) : A(std::move(a)) {}
  int size() const override { return static_cast<int>(A.rows()); }
  void derivative(double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> d) override {
    d = A * x;
  }
  bool has_newton() const override { return true; }
  bool newton_factor(double gh) override {
    lu.compute(Eigen::MatrixXd::Identity(A.rows(), A.cols()) - gh * A);
    return true;
  }
  void newton_solve(Eigen::Ref<Eigen::VectorXd> rhs) override { rhs = lu.solve(Eigen::VectorXd(rhs)); }
};

// Integrates to T with error control; returns the state at T (the last step ends on T).
Eigen::VectorXd esdirk_to(Linear& sys, Eigen::VectorXd x, double T, double tol, StepStats* stats = nullptr) {
  Esdirk32 es(sys.size(), tol, tol);
  Eigen::VectorXd f(sys.size());
  double t = 0.0;
  sys.derivative(t, x, f);
  double h = es.initial_step(sys, t, x, f, T);
  while (t < T) {
    double h_try = std::min(h, T - t), h_next = h_try;
    while (!es.try_step(sys, t, x, h_try, f, h_next)) h_try = std::min(h_next, T - t);
    t = (h_try == T - t) ? T : t + h_try;
    sys.derivative(t, x, f);
    h = h_next;
  }
  if (stats) *stats = es.stats();
  return x;
}

// Largest relative difference between (I - gh J)^-1 b from the banded augmented system and from the
// dense forward-difference Jacobian of calc_derivative, over a few right-hand sides.
double newton_vs_dense(const Model& m, double gh) {
  const Eigen::VectorXd x = initial_state(m);
  const int n = m.layout.size;
  Scratch s(m);
  Eigen::VectorXd f0(n), f1(n);
  calc_derivative(m, 0.0, x, s, f0);
  Eigen::MatrixXd J(n, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd xp = x;
    const double d = 1e-7 * std::max(1.0, std::abs(x[j]));
    xp[j] += d;
    calc_derivative(m, 0.0, xp, s, f1);
    J.col(j) = (f1 - f0) / d;
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(n, n) - gh * J);
  NewtonMatrix nm(m);
  nm.evaluate(0.0, x, s);
  REQUIRE(nm.factor(gh));
  double worst = 0.0;
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index i) { return std::sin(1.0 + i * (trial + 1.3)); });
    const Eigen::VectorXd dense = lu.solve(b);
    nm.solve(b);
    worst = std::max(worst, (b - dense).norm() / dense.norm());
  }
  return worst;
}

}  // namespace

// y' = A y, A = [-1000 999; 0 -1], y(0) = (1, 1): y1 = y2 = exp(-t). L-stable: the step follows the slow
// mode, not 1/1000 (explicit schemes need h < 0.003); the error at t = 10 is within 10 tol of exp(-10)
// relative to the solution's scale (the global error of a per-step control is of order tol).
TEST_CASE("esdirk3 on a stiff linear system: L-stable steps, error of the order of the tolerance", "[implicit]") {
  Eigen::MatrixXd A(2, 2);
  A << -1000.0, 999.0, 0.0, -1.0;
  Linear sys(A);
  StepStats st;
  const Eigen::VectorXd x = esdirk_to(sys, Eigen::Vector2d(1.0, 1.0), 10.0, 1e-6, &st);
  CHECK(std::abs(x[0] - std::exp(-10.0)) < 1e-5);
  CHECK(std::abs(x[1] - std::exp(-10.0)) < 1e-5);
  CHECK(st.accepted < 200);
  CHECK(st.max_step > 0.05);
  CHECK(st.newton_failures == 0);  // linear: one Newton iteration converges exactly
}

// x'' = -x: the global error at t = 10 falls with the tolerance (tol^1 expected for a third-order pair
// under per-step control of its second-order estimate; at least 100x over 3 decades asked, i.e. order 2/3).
TEST_CASE("esdirk3 tolerance proportionality on the harmonic oscillator", "[implicit]") {
  Eigen::MatrixXd A(2, 2);
  A << 0.0, 1.0, -1.0, 0.0;
  auto err = [&](double tol) {
    Linear sys(A);
    const Eigen::VectorXd x = esdirk_to(sys, Eigen::Vector2d(1.0, 0.0), 10.0, tol);
    return std::hypot(x[0] - std::cos(10.0), x[1] + std::sin(10.0));
  };
  const double e4 = err(1e-4), e7 = err(1e-7);
  WARN("harmonic oscillator: error " << e4 << " at 1e-4, " << e7 << " at 1e-7");
  CHECK(e7 < 1e-5);
  CHECK(e4 / e7 > 100.0);
}

// BandLu against a dense LU on a banded matrix that needs row interchanges (zero diagonal).
TEST_CASE("band LU with partial pivoting solves like a dense LU", "[implicit]") {
  const int n = 40, kl = 3, ku = 2;
  BandLu b(n, kl, ku);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = std::max(0, j - ku); i <= std::min(n - 1, j + kl); ++i)
      D(i, j) = b.at(i, j) = (i == j) ? 0.0 : std::sin(1.0 + 3 * i + 7 * j);
  REQUIRE(b.factor());
  Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  const Eigen::VectorXd dense = D.partialPivLu().solve(rhs);
  b.solve(rhs);
  CHECK((rhs - dense).norm() < 1e-10 * dense.norm());
}

// clear() after a factorization zeroes only that factorization's profile (each column's rows top .. low,
// band_lu.hpp). Refilled with a matrix of another pattern and other pivots, the storage must factor and
// solve exactly as a fresh one: a full band first (wide fill), then one with a wide block at one end and
// a narrow band elsewhere (the coupled system's shape), then a singular one (after which the next clear
// is a full one), then the others again. It fails when the clear leaves out a column's top row, and when a
// row's end is not followed through the fill-in.
TEST_CASE("band LU: a cleared factorization refills as a fresh one, bit for bit", "[implicit]") {
  const int n = 30, kl = 6, ku = 5;
  auto fresh_pattern = [](int kind, int i, int j) {
    const bool wide = kind == 0 || (i < 10 && j < 10), singular_col = kind == 2 && j == 12;
    return (wide || std::abs(i - j) <= 1) && !singular_col;
  };
  auto fill = [&](BandLu& b, int kind) {
    for (int j = 0; j < n; ++j)
      for (int i = std::max(0, j - ku); i <= std::min(n - 1, j + kl); ++i)
        b.at(i, j) = !fresh_pattern(kind, i, j) ? 0.0 : (i == j && kind != 1 ? 0.0 : std::cos(0.3 + 2 * i + 5 * j + kind));
  };
  BandLu reused(n, kl, ku);
  for (int kind : {0, 1, 2, 0, 1}) {
    reused.clear();
    fill(reused, kind);
    BandLu fresh(n, kl, ku);
    fill(fresh, kind);
    INFO("kind " << kind);
    const bool ok = fresh.factor();
    REQUIRE(reused.factor() == ok);
    CHECK(ok == (kind != 2));
    if (!ok) continue;
    Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0), b = a;
    fresh.solve(a);
    reused.solve(b);
    CHECK(a == b);
    // Told where each column's and each row's pattern ends (set_lowest_rows, set_last_columns), the LU
    // looks for a column's last nonzero from there, and swaps and updates each row only up to its last
    // possibly nonzero column, followed through the fill-in: the same factors.
    BandLu hinted(n, kl, ku);
    std::vector<int> lowest(n), last(n);
    for (int j = 0; j < n; ++j) {
      lowest[j] = last[j] = j;
      for (int i = j; i <= std::min(n - 1, j + kl); ++i)
        if (fresh_pattern(kind, i, j)) lowest[j] = i;
      for (int c = j; c <= std::min(n - 1, j + ku); ++c)
        if (fresh_pattern(kind, j, c)) last[j] = c;
    }
    hinted.set_lowest_rows(lowest);
    hinted.set_last_columns(last);
    fill(hinted, kind);
    REQUIRE(hinted.factor());
    Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    hinted.solve(c);
    CHECK(c == a);
  }
}

// The Schur complement of the augmented (states + tensions) band matrix is I - gh J of the ODE whose f
// solves the tensions: both solves must agree to the forward-difference error of the two Jacobians
// (relative steps 1e-7 and 1.5e-8, so about 1e-6 of gh |J| ~ 1). Three kinds of ends: point (sphere),
// towfish behind the prescribed point, tow vehicle + towfish.
TEST_CASE("esdirk3 Newton matrix: banded augmented solve equals the dense ODE Jacobian's", "[implicit]") {
  for (const double gh : {0.05, 0.5}) {
    CHECK(newton_vs_dense(load("oracles/steady_tow_1000m.yaml", {"cable.links=12"}), gh) < 1e-5);
    CHECK(newton_vs_dense(load("prescribed.yaml", {"cable.links=8"}), gh) < 1e-5);
    CHECK(newton_vs_dense(load("default.yaml", {"cable.links=8"}), gh) < 1e-5);
  }
}

// The joints' positions are eliminated before the factorization (dr = b_r + gh dv exactly): the factored
// system holds 4 unknowns per link (velocity, tension) where the augmented one held 7, and the cable's
// half-bandwidths are 7 where they were 13 (the 100-link cable: 400 unknowns, not 700). The bodies keep
// their blocks' width. The solve test above checks that the result is the same.
TEST_CASE("esdirk3 Newton matrix: the joints' positions are not factored", "[implicit]") {
  const Model bare = load("bench/turn-1000m.yaml");
  const NewtonMatrix nb(bare);
  CHECK(nb.size() == bare.layout.size + bare.layout.links - 3 * bare.layout.free_joints);
  CHECK(nb.size() == 400);
  CHECK(nb.lower() <= 7);
  CHECK(nb.upper() <= 7);
  const Model coupled = load("default.yaml");
  const NewtonMatrix nc(coupled);
  CHECK(nc.size() == coupled.layout.size + coupled.layout.links - 3 * coupled.layout.free_joints);
  CHECK(nc.lower() <= 40);
}

// A body's block is split by what its rows depend on (newton_matrix.cpp): the servo rates, controllers and
// guidance reach only the body's inner rows, so their columns share evaluations with the cable columns
// beside the body; only the pose reaches the neighbouring joints, and the end link's constraint sees the
// groups that drive the tow point's acceleration. With one group per body the coupled default's Jacobian
// took 53 colours (55 evaluations of R) and the prescribed towfish's 46; as a pose and one more group 50
// and 41; now 37 and 34. 37 is the number of columns that reach the first link's constraint row (the tow
// vehicle's 23 dynamic states, two joints and two tensions), so no colouring of this pattern needs fewer.
// The solves above check that no dependency was lost.
TEST_CASE("esdirk3 Newton matrix: a body's internal states share the Jacobian's evaluations with the cable",
          "[implicit]") {
  CHECK(NewtonMatrix(load("default.yaml")).colours() <= 37);
  CHECK(NewtonMatrix(load("prescribed.yaml")).colours() <= 34);
}

// The split knows every kind of body state of the present layouts; a state of another kind would get a
// wrong pattern, so it is refused rather than guessed (here the tow vehicle's fuel slot unnamed).
TEST_CASE("esdirk3 Newton matrix: a body state of no known kind is refused", "[implicit]") {
  Model m = load("default.yaml");
  REQUIRE(m.layout.top.fuel >= 0);
  m.layout.top.fuel = -1;
  CHECK_THROWS_WITH(NewtonMatrix(m), Catch::Matchers::Contains("is of no kind its pattern knows"));
}

namespace {

struct Errors {
  double peak_tension, peak_depth;  ///< relative to the reference's
  double rms_depth, final_depth;    ///< [m]: the depth history at the output times, the end body's depth at T
  long steps;
};

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

Errors against(const RunResult& r, const RunResult& ref, const Model& m) {
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const auto &d = channel(r, "depth"), &dr = channel(ref, "depth");
  REQUIRE(d.size() == dr.size());
  double ss = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) ss += (d[i] - dr[i]) * (d[i] - dr[i]);
  const double T = max_of(channel(r, "tension_top")), Tr = max_of(channel(ref, "tension_top"));
  const double z = joint_position(m, m.sim.duration, r.final_state, m.layout.links).z();
  const double zr = joint_position(m, m.sim.duration, ref.final_state, m.layout.links).z();
  return {std::abs(T - Tr) / Tr, std::abs(max_of(d) - max_of(dr)) / max_of(dr),
          std::sqrt(ss / static_cast<double>(d.size())), std::abs(z - zr), r.stats.accepted};
}

std::pair<Model, RunResult> run_at(const std::string& cfg, std::vector<std::string> sets, const char* tol) {
  sets.push_back("simulation.integrator=esdirk3");
  if (tol) {
    sets.push_back(std::string("simulation.relative_tolerance=") + tol);
    sets.push_back(std::string("simulation.absolute_tolerance=") + tol);
  }
  Model m = load(cfg, sets);
  RunResult r = run_simulation(m, initial_state(m));
  return {std::move(m), std::move(r)};
}

// Errors at the default tolerances (rtol 1e-4, atol 1e-6), then at rtol = atol = 1e-4, 1e-5, 1e-6,
// against a run at 1e-8.
std::vector<Errors> tolerance_ladder(const std::string& cfg, const std::vector<std::string>& sets) {
  const auto [mref, ref] = run_at(cfg, sets, "1e-8");
  REQUIRE(ref.status.code == RunStatus::Code::ok);
  std::vector<Errors> out;
  for (const char* tol : {static_cast<const char*>(nullptr), "1e-4", "1e-5", "1e-6"}) {
    const auto [m, r] = run_at(cfg, sets, tol);
    out.push_back(against(r, ref, m));
    const Errors& e = out.back();
    WARN(cfg << " tol " << (tol ? tol : "default") << ": " << e.steps << " steps, peak tension " << e.peak_tension
             << ", peak depth " << e.peak_depth << " (relative), rms depth " << e.rms_depth << " m, final depth "
             << e.final_depth << " m");
  }
  return out;
}

// Observed order of the error in the tolerance between 1e-4 and 1e-6.
double order(double e_default, double e_tight) { return std::log10(e_default / e_tight) / 2.0; }

// Tolerance proportionality: with the step set by the tolerance (max_step_s out of the way), the global
// error of a third-order pair controlled per step by its second-order estimate goes as tol^(3/3). Asked:
// the RMS of the depth history at least as tol^0.4 (measured 0.77 on the short turn, 0.8 on the full one:
// the cubic Hermite output between steps of tens of seconds, which the error test does not see, and the
// kinks of f keep it below 1). The error at one time (the final depth) is no measure of the order: it
// changes sign along the run (measured 2.9e-6 m at 1e-4 and 6.9e-5 m at 1e-6).
void check_ladder(const std::vector<Errors>& e) { CHECK(order(e[1].rms_depth, e[3].rms_depth) > 0.4); }

}  // namespace

// The accuracy target of issue 9: at the default tolerance, peak top tension and peak depth within 0.1 %
// of a tight-tolerance reference (measured here: 1.0e-4 and 4.9e-7).
TEST_CASE("esdirk3 convergence: the issue-9 turn, 20 links, first 800 s", "[implicit]") {
  const std::vector<std::string> sets = {"cable.links=20", "simulation.duration_s=800"};
  const std::vector<Errors> e = tolerance_ladder("bench/turn-1000m.yaml", sets);
  CHECK(e[0].peak_tension < 1e-3);
  CHECK(e[0].peak_depth < 1e-3);
  std::vector<std::string> free_step = sets;
  free_step.push_back("simulation.max_step_s=100");
  const std::vector<Errors> f = tolerance_ladder("bench/turn-1000m.yaml", free_step);
  check_ladder(f);
}

// The coupled default: peak top tension and peak depth within 0.1 % (issue 9's target; measured 2.5e-4
// and 1.8e-5 on 2026-12-17), and the depth history converging (the RMS depth error falls by more than 4
// from 1e-4 to 1e-6). Until that day the peak tension was 0.75 % off: the calibrated depth loop and a
// power-limited governor sit at their limits, where conditional-integration anti-windup made f jump
// (physics/pid.hpp). The step count is the cost: 251 steps in 300 s at the default tolerances, where
// 1 213 were needed before back-calculation and 623 while a Newton failure's step bound still grew by
// 2 % a step after the steps had passed the failure (integrate/esdirk.cpp); asked: fewer than 400.
TEST_CASE("esdirk3 convergence: the coupled default", "[implicit]") {
  const std::vector<Errors> e = tolerance_ladder("default.yaml", {});
  CHECK(e[0].peak_tension < 1e-3);
  CHECK(e[0].peak_depth < 1e-3);
  CHECK(e[3].rms_depth < 0.25 * e[1].rms_depth);
  CHECK(e[0].steps < 400);
}

// The full turn of the benchmark (about a minute): measured 1e-4 and 6e-7 at the default tolerance.
TEST_CASE("esdirk3 convergence: the issue-9 turn in full (100 links, 2400 s)", "[implicit][.long]") {
  const std::vector<Errors> e = tolerance_ladder("bench/turn-1000m.yaml", {});
  CHECK(e[0].peak_tension < 1e-3);
  CHECK(e[0].peak_depth < 1e-3);
  check_ladder(tolerance_ladder("bench/turn-1000m.yaml", {"simulation.max_step_s=100"}));
}

// Step statistics in the run file and on the command's line. RK4: every step accepted at its fixed size.
// esdirk3: a steady tow lets the step grow to max_step_s (5 s by default) within 60 s.
TEST_CASE("towsim run writes the integrator's step statistics", "[cli][h5][implicit]") {
  const towsim::test::TempDir d("step-stats");
  const auto out = d.path / "run.h5";
  const std::string cfg = std::string(TOWSIM_CONFIG_DIR) + "/oracles/steady_tow_1000m.yaml";
  const auto rk4 = towsim::test::towsim_cli("run " + cfg + " --set simulation.duration_s=5 --set simulation.integrator=rk4 "
                                            "--set simulation.step_s=0.05 --set simulation.jacobian_refresh_steps=null -o " + out.string());
  REQUIRE(rk4.code == 0);
  {
    const auto f = towsim::io::H5File::open_read(out.string());
    CHECK(f.attr_int("/", "steps_accepted") == 100);
    CHECK(f.attr_int("/", "newton_failures") == 0);
    CHECK(f.attr_double("/", "step_max_s") == Approx(0.05));
  }
  const auto es = towsim::test::towsim_cli("run " + cfg + " --set simulation.duration_s=60 "
                                           "--set simulation.integrator=esdirk3 --set simulation.step_s=null --set simulation.jacobian_refresh_steps=null -o " +
                                               out.string());
  REQUIRE(es.code == 0);
  CHECK_THAT(es.out, Catch::Contains("Newton failures"));
  const auto f = towsim::io::H5File::open_read(out.string());
  const long long accepted = f.attr_int("/", "steps_accepted");
  CHECK(accepted == f.attr_int("/", "steps"));
  CHECK(accepted < 100);
  CHECK(f.attr_int("/", "jacobians") >= 1);
  CHECK(f.attr_int("/", "factorizations") >= 1);
  CHECK(f.attr_int("/", "newton_iterations") >= 3 * accepted);  // three implicit stages a step
  CHECK(f.attr_double("/", "step_max_s") == Approx(5.0));
  CHECK(f.attr_double("/", "step_min_s") < f.attr_double("/", "step_max_s"));
}

// Waypoint guidance switches its line between steps (nav/guidance_law.hpp), so error-controlled steps end
// before the vehicle passes its active waypoint (waypoint_step_bound). Trials case 1 (20 m on 50 m, a
// 250 m figure 8 of waypoints 10 m apart): before the bound, esdirk3 steps of up to 5 s flew up to two
// waypoints on a stale line, and even at rtol 1e-7 the turn's minimum tension came out 3.7 % low and the
// RMV's roll extreme +6.9 deg where RK4 (converged: h = 0.05 s and 0.01 s agree within 1e-5) gives
// -4.52 deg. Bounds: the tension history within 0.5 % and the RMV roll within 0.3 deg of RK4's at every
// output time (measured 2026-12-17: 1.3e-4 on the turn minimum, 0.06 deg on the roll extreme).
TEST_CASE("esdirk3 flies a waypoint figure 8 as RK4 does", "[implicit][navigation]") {
  const std::vector<std::string> sets{"simulation.duration_s=620", "vehicle.guidance.figure8.leg_length_m=400",
                                      "towfish.control.depth_setpoint_m=20", "cable.length_m=50", "cable.links=10",
                                      "vehicle.propulsion.governor.rpm_setpoint=1895"};
  std::vector<std::string> implicit = sets;
  implicit.push_back("simulation.integrator=esdirk3");
  const Model ref_m = load("figure8.yaml", sets), m = load("figure8.yaml", implicit);
  const RunResult ref = run_simulation(ref_m, initial_state(ref_m)), r = run_simulation(m, initial_state(m));
  REQUIRE(ref.status.code == RunStatus::Code::ok);
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const auto &T = channel(r, "tension_top"), &Tr = channel(ref, "tension_top");
  const auto &roll = channel(r, "rmv_roll"), &roll_r = channel(ref, "rmv_roll");
  REQUIRE(T.size() == Tr.size());
  double dT = 0.0, droll = 0.0;
  for (std::size_t i = 0; i < T.size(); ++i) {
    dT = std::max(dT, std::abs(T[i] / Tr[i] - 1.0));
    droll = std::max(droll, std::abs(roll[i] - roll_r[i]));
  }
  INFO("tension " << dT << ", roll " << droll * 180.0 / 3.14159265358979323846 << " deg; " << r.stats.accepted
                    << " steps, " << r.evaluations << " evaluations, " << r.stats.jacobians << " Jacobians");
  CHECK(dT < 5e-3);
  CHECK(droll < 0.3 * 3.14159265358979323846 / 180.0);
  // The cost. Each waypoint switch makes f jump at a step's end; the Newton predictor extrapolated the
  // last step's cubic across it until 2026-12-17 (Esdirk32::restart): 62 335 evaluations, 822 Jacobians
  // and 342 Newton failures here, now 15 503, 28 and 2. Asked: fewer than 25 000 evaluations.
  CHECK(r.evaluations < 25000);
  // The rudder servo's rate, near zero between the rudder's moves, held the steps to atol (1e-6 rad/s) until
  // its error was measured against its rate limit (state_magnitudes): 1 767 steps and 436 rejections, now
  // 1 206 and 29 (10 962 evaluations where there were 15 002), within the bounds above.
  CHECK(r.stats.accepted < 1500);
  CHECK(r.stats.rejected < 100);
}

// One run on several cores (issue 9): the Jacobian's colour evaluations shared out over the threads, each
// with its own scratch, and the recorder's output samples on a thread of their own beside the steps, which
// takes colours between its samples. Every column and every sample is computed from the same inputs on any
// thread, so the Newton matrix and the whole run must be identical bit for bit on 1, 2 and 3 threads (3
// divides neither the colour count nor most steps' output counts, so the threads get unequal shares); a
// thread sharing another's work arrays would show as a difference.
TEST_CASE("esdirk3's Jacobian and the recorder on several threads give the same run bit for bit", "[implicit]") {
  const Model m = load("default.yaml", {"simulation.integrator=esdirk3", "simulation.duration_s=100"});
  const Eigen::VectorXd x = initial_state(m);
  Scratch s(m);
  SharedLoop loop(3, 0);  // the calling thread and two of the loop's own
  NewtonMatrix one(m), three(m);
  three.share(&loop);
  CHECK(three.threads() == 3);
  one.evaluate(0.0, x, s);
  three.evaluate(0.0, x, s);
  REQUIRE(one.factor(0.2));
  REQUIRE(three.factor(0.2));
  Eigen::VectorXd b1 = Eigen::VectorXd::LinSpaced(m.layout.size, -1.0, 1.0), b3 = b1;
  one.solve(b1);
  three.solve(b3);
  CHECK(b1 == b3);

  const RunResult r1 = run_simulation(m, x);
  RunOptions two;
  two.threads = 2;
  const RunResult r2 = run_simulation(m, x, two);
  REQUIRE(r1.status.code == RunStatus::Code::ok);
  CHECK(r1.stats.jacobians > 5);  // 8 in the first 100 s of the turn
  CHECK(r1.stats.accepted == r2.stats.accepted);
  CHECK(r1.history.columns == r2.history.columns);
  CHECK(r1.final_state == r2.final_state);
  RunOptions three_threads;
  three_threads.threads = 3;
  const RunResult r3 = run_simulation(m, x, three_threads);
  CHECK(r1.history.columns == r3.history.columns);
  CHECK(r1.history.shapes == r3.history.shapes);
}

// With threads > 1 the samples are computed on the recorder's own thread while the steps go on
// (run/recorder.hpp). A run that stops early (here the towfish past a 0.5 deg roll limit in the turn) hands
// over its last points before it returns: the two-thread history is the one-thread history, to the last
// sample before the failure, bit for bit.
TEST_CASE("a run that loses control records on two threads all that it records on one", "[implicit][status]") {
  const Model m = load("default.yaml", {"limits.towfish_roll_deg=0.5", "output.rate_hz=50"});
  const Eigen::VectorXd x = initial_state(m);
  const RunResult r1 = run_simulation(m, x);
  RunOptions two;
  two.threads = 2;
  const RunResult r2 = run_simulation(m, x, two);
  REQUIRE(r1.status.code == RunStatus::Code::lost_control);
  REQUIRE(r2.status.code == RunStatus::Code::lost_control);
  CHECK(r2.status.time == r1.status.time);
  REQUIRE(r1.history.samples() > 1000);
  CHECK(r2.history.samples() == r1.history.samples());
  CHECK(r1.history.columns == r2.history.columns);
  const auto& t = r1.history.columns[r1.history.column("time")];
  // The output times of the step that lost control are recorded too, up to the loss, and then the state
  // that lost control at the time the status names: the towfish's roll past its limit.
  CHECK(t.back() == r1.status.time);
  CHECK(t[t.size() - 2] < r1.status.time);
  CHECK(t[t.size() - 2] > r1.status.time - 0.02 - 1e-9);
  const auto& roll = r1.history.columns[r1.history.column("roll")];
  CHECK(std::abs(roll.back()) > m.sim.towfish_roll_limit);
}

// towsim run -j: the threads are the run's own; the file's histories do not depend on them.
TEST_CASE("towsim run -j 2 writes the same histories as -j 1", "[cli][implicit]") {
  const towsim::test::TempDir d("run-threads");
  const std::string cfg = std::string(TOWSIM_CONFIG_DIR) + "/default.yaml";
  const std::string sets = " --set simulation.integrator=esdirk3 --set simulation.duration_s=40";
  const auto a = towsim::test::towsim_cli("run " + cfg + sets + " -j 1 -o " + (d.path / "1.h5").string());
  const auto b = towsim::test::towsim_cli("run " + cfg + sets + " -j 2 -o " + (d.path / "2.h5").string());
  REQUIRE(a.code == 0);
  REQUIRE(b.code == 0);
  const auto f1 = towsim::io::H5File::open_read((d.path / "1.h5").string());
  const auto f2 = towsim::io::H5File::open_read((d.path / "2.h5").string());
  for (const char* c : {"tension_top", "depth", "rmv_roll", "rmv_engine_rpm"})
    CHECK(f1.read_doubles(std::string("/history/") + c) == f2.read_doubles(std::string("/history/") + c));
  CHECK(towsim::test::towsim_cli("run " + cfg + sets + " -j x -o " + (d.path / "3.h5").string()).code != 0);
}

TEST_CASE("esdirk3's kept Jacobian, turned about the vertical, is the Jacobian of the turned state", "[implicit]") {
  // Mid-turn state of the coupled default (8 links), and the same state turned by 0.4 rad about the vertical:
  // NED positions and velocities rotated, attitudes premultiplied by the yaw rotation, the heading command
  // shifted; body-axis velocities, controls and tensions unchanged. The equations are symmetric under this
  // (no current): f(turned x) is f(x) turned. So the solves with the Jacobian evaluated at x and turned
  // (NewtonMatrix::turn_to) must equal the solves with the Jacobian evaluated at the turned state, within
  // the forward differences' noise; unturned they differ by the rotation itself.
  const Model m = load("default.yaml", {"cable.links=8", "simulation.integrator=esdirk3", "simulation.duration_s=100"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const Eigen::VectorXd& x = r.final_state;
  const double t = m.sim.duration, delta = 0.4;
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(delta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Quaterniond qz(Eigen::AngleAxisd(delta, Eigen::Vector3d::UnitZ()));
  const StateLayout& L = m.layout;
  auto turn = [&](Eigen::VectorXd v, bool tangent) {
    for (const BodySlots* B : {&L.top, &L.bottom}) {
      v.segment<3>(B->pose) = Rz * v.segment<3>(B->pose);
      const Eigen::Quaterniond q(v[B->pose + 3], v[B->pose + 4], v[B->pose + 5], v[B->pose + 6]);
      const Eigen::Quaterniond p = qz * q;  // linear in q: the same map for states and tangents
      v.segment<4>(B->pose + 3) << p.w(), p.x(), p.y(), p.z();
    }
    for (int j = 1; j <= L.free_joints; ++j) {
      v.segment<3>(L.joint(j)) = Rz * v.segment<3>(L.joint(j));
      v.segment<3>(L.joint(j) + 3) = Rz * v.segment<3>(L.joint(j) + 3);
    }
    if (!tangent) v[L.top.guidance] += delta;  // the heading command shifts; its perturbations do not
    return v;
  };
  const Eigen::VectorXd xr = turn(x, false);
  Scratch s(m);
  Eigen::VectorXd f(L.size), fr(L.size);
  calc_derivative(m, t, x, s, f);
  calc_derivative(m, t, xr, s, fr);
  INFO("symmetry of f: |f(Qx) - Q f(x)| / |f| = " << (fr - turn(f, true)).norm() / f.norm());
  REQUIRE((fr - turn(f, true)).norm() <= 1e-9 * f.norm());
  const double gh = 0.5;
  NewtonMatrix kept(m), fresh(m);
  kept.evaluate(t, x, s);
  REQUIRE(kept.factor(gh));
  fresh.evaluate(t, xr, s);
  REQUIRE(fresh.factor(gh));
  double turned = 0.0, unturned = 0.0;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(L.size, [&](Eigen::Index i) { return std::sin(1.0 + i * (trial + 1.3)); });
    Eigen::VectorXd y = b, yk = b, yu = b;
    fresh.solve(y);
    kept.turn_to(t, x);
    kept.solve(yu);
    kept.turn_to(t, xr);
    kept.solve(yk);
    turned = std::max(turned, (yk - y).norm() / y.norm());
    unturned = std::max(unturned, (yu - y).norm() / y.norm());
  }
  INFO("turned " << turned << ", unturned " << unturned);
  CHECK(turned < 1e-5);
  CHECK(unturned > 0.01);
}

TEST_CASE("esdirk3 keeps its Jacobian through the coupled default's steady turn", "[implicit]") {
  // Measured: 65 Jacobians and 11 Newton failures with the yaw-turned Jacobian; 92 and 19 without it (53 and
  // 6 since the step after the turn's start begins from the first-step estimate).
  const Model m = load("default.yaml", {"simulation.integrator=esdirk3"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  INFO(r.stats.jacobians << " Jacobians, " << r.stats.newton_failures << " Newton failures");
  CHECK(r.stats.jacobians < 80);
}

// The default's turn starts at a schedule breakpoint (t = 60 s), where the rudder is thrown over and f's
// slope jumps. The step after it used to start at the last step's size (5 s) and took 9 failed attempts
// (5 Newton failures, 4 error rejections) to come down to 0.045 s; in the whole run 11 Newton failures and
// 19 rejections. Started from the first-step estimate at the new f: 6 and 11, and 5 021 evaluations
// where there were 5 642 (820 M instructions against 873 M, callgrind).
TEST_CASE("esdirk3 starts the step after a schedule breakpoint from the first-step estimate", "[implicit]") {
  const Model m = load("default.yaml", {});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  INFO(r.stats.newton_failures << " Newton failures, " << r.stats.rejected << " rejected steps");
  CHECK(r.stats.newton_failures <= 8);
  CHECK(r.stats.rejected <= 14);
}

// The RMV's depth and roll loops' integrals pass through their limits in and after the default's turn
// (the depth loop's ki I from -0.055 to +0.018 and back, its limit 0.043). At a hard clamp the slope of f
// jumps there: with a Jacobian taken on one side and a stage on the other, Newton converged linearly
// (contraction 0.35 to 0.6 with a fresh Jacobian) or failed, 6 times in the run, with 11 rejected steps
// and 53 Jacobians. With the integral limits' corners rounded (physics/pid.hpp): 0 failures, 3 rejections,
// 45 Jacobians, and 748 M instructions against 814 M (callgrind). Since the tow vehicle's actuator rates
// are measured against their rate limits (state_magnitudes): 1 failure, 3 rejections and 49 Jacobians,
// against 8, 9 and 57 with the corners made sharp again (kSoftCorner 1e-9).
TEST_CASE("esdirk3 runs the coupled default without a Newton failure where its loops pass their limits", "[implicit][control]") {
  const Model m = load("default.yaml", {});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  INFO(r.stats.newton_failures << " Newton failures, " << r.stats.rejected << " rejected steps, " << r.stats.jacobians
                               << " Jacobians");
  CHECK(r.stats.newton_failures <= 2);
  CHECK(r.stats.rejected <= 6);
  CHECK(r.stats.jacobians <= 50);
}

// Each implicit stage's Newton iterations start from a predictor and stop at 1 % of the tolerance in the
// Newton weights. In the coupled default: 3.16 iterations a stage with every stage started from the last
// step's cubic and componentwise weights; 2.90 with the later two stages started from this step's slopes;
// 2.62 with the vector-length Newton weights alone (newton_magnitudes); 2.31 with both.
TEST_CASE("esdirk3 solves the coupled default's stages in few Newton iterations", "[implicit]") {
  const Model m = load("default.yaml", {});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  const double stages = 3.0 * static_cast<double>(r.stats.accepted + r.stats.rejected);
  INFO(r.stats.newton_iterations << " iterations in " << stages << " stages");
  CHECK(r.stats.newton_iterations < 2.5 * stages);
}

// With 200 links of 1.25 m the stages of a 1 s step in the turn are stiff enough (c h / l about 60) that
// the heading change across the step (0.04 rad) spoils a Jacobian turned to the step's start only: Newton
// failed 135 times, 91 of them with a fresh Jacobian, in 336 steps. Turned to each stage's predictor: 47
// failures in 225 steps, and 0.39 s of wall time against 0.66 s (one run each, same binary).
TEST_CASE("esdirk3's kept Jacobian follows each stage's heading on a long coupled cable in the turn",
          "[implicit]") {
  const Model m = load("default.yaml", {"cable.links=200"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  INFO(r.stats.accepted << " steps, " << r.stats.newton_failures << " Newton failures");
  CHECK(r.stats.newton_failures < 80);
  CHECK(r.stats.accepted < 280);
}

// A prescribed tow at 16 kn around a 50 m circle whips the towfish between 0.5 and 11 m/s; its tail fins
// are commanded to -73 to +82 deg against 25 deg of travel and sit at their stops and rate limits, leaving
// them again, all through the turn. With the rate held at zero at a stop and at the rate limit (jumps of f
// in the state), esdirk3 took 3 637 steps and 1 613 Newton failures in the first 120 s, with steps down to
// 5e-6 s; with the continuous actuator law 1 225 steps and 57 failures, the smallest 8e-4 s. (The steps
// are now also held below 0.075 s by the straight tow's unstable fin mode, test_stability.cpp.) The
// smallest step is one step's statistic and moves with any parameter: over cable drags 0.60 to 0.66 it
// ran from 2.7e-4 s (the shipped fit's 0.6256, one step) to 3.1e-3 s, with 2 376 to 2 472 steps and 28 to
// 50 failures (2026-12-18). A collapse is many steps and failures and steps of microseconds, so asked, at
// the shipped drag and at both ends of that range: fewer than 200 failures and 3 000 steps, no step below
// 1e-4 s (50 times the old collapse's).
TEST_CASE("esdirk3 keeps its steps where the towfish's fins sit at their stops and rate limits", "[implicit][actuator]") {
  for (const char* drag : {"", "cable.loading.normal_drag_coeff=0.60", "cable.loading.normal_drag_coeff=0.66"}) {
    std::vector<std::string> sets{"tow_point.speed_kn=16", "tow_point.turn.diameter_m=50", "simulation.duration_s=120",
                                  "towfish.control.gain_schedule=null"};
    if (*drag) sets.push_back(drag);
    const Model m = load("prescribed.yaml", sets);
    const RunResult r = run_simulation(m, initial_state(m));
    INFO((*drag ? drag : "the shipped drag") << ": " << r.stats.accepted << " steps, " << r.stats.newton_failures
                                               << " Newton failures, smallest " << r.stats.min_step);
    REQUIRE(r.status.code == RunStatus::Code::ok);
    CHECK(r.stats.newton_failures < 200);
    CHECK(r.stats.accepted < 3000);
    CHECK(r.stats.min_step > 1e-4);
  }
}

// The size estimate that `towsim check` prints and the limits use: for error-controlled steps it used to
// count duration_s / max_step_s (60 steps for the coupled default, which takes over 200). A typical step
// with a body and a cost per step now put the count within a factor of 2 of the steps taken here (the
// shipped configs' range, docs/exit-codes.md); the wall-time figure is checked by no test (timing).
TEST_CASE("the size estimate counts the steps an error-controlled run takes, within a factor of 2",
          "[implicit][limits]") {
  for (const char* name : {"default.yaml", "prescribed.yaml"}) {
    Model m = load(name, {});
    REQUIRE(m.sim.method == Simulation::Method::esdirk3);
    const config::RunEstimate e = config::estimate_run(m);
    const RunResult r = run_simulation(m, initial_state(m));
    REQUIRE(r.status.code == RunStatus::Code::ok);
    const double taken = static_cast<double>(r.stats.accepted + r.stats.rejected);
    INFO(name << ": estimate " << e.steps << " steps, taken " << taken);
    CHECK(e.adaptive);
    CHECK(e.steps > 0.5 * taken);
    CHECK(e.steps < 2.0 * taken);
    CHECK(e.seconds > 0.0);
  }
}

// esdirk3's error weights (OdeSystem::magnitudes): |x_i| for every state but the tow vehicle's servo rates,
// which are measured against their rate limits; the towfish's fins keep |x_i| (docs/implicit.md, "Error
// weights").
TEST_CASE("the error weights measure the tow vehicle's servo rates against their rate limits, and nothing else", "[implicit]") {
  const Model m = load("default.yaml");
  Eigen::VectorXd x = initial_state(m), mag(x.size());
  x *= -1.0;  // signs do not matter
  state_magnitudes(m, x, mag);
  std::vector<int> rate_slots;
  for (int k = 0; k < m.layout.top.surfaces; ++k) {
    const int o = m.layout.top.actuator(k) + 1;
    rate_slots.push_back(o);
    CHECK(mag[o] == std::max(std::abs(x[o]), m.top.vehicle.surfaces[k].actuator.rate_limit));
    CHECK(mag[o] >= m.top.vehicle.surfaces[k].actuator.rate_limit);
  }
  REQUIRE(rate_slots.size() == 5);
  for (int i = 0; i < x.size(); ++i)
    if (std::find(rate_slots.begin(), rate_slots.end(), i) == rate_slots.end()) CHECK(mag[i] == std::abs(x[i]));
  const Model p = load("prescribed.yaml");  // a towfish behind the prescribed point: every state at |x_i|
  Eigen::VectorXd y = initial_state(p), mp(y.size());
  state_magnitudes(p, y, mp);
  CHECK(mp == y.cwiseAbs());
}

// The Newton iterations' weights (OdeSystem::newton_magnitudes): the error weights', but each 3-vector of
// the state at least its length (a joint's position and velocity, a body's velocity and rates), and the
// towfish's servo rates at least their rate limits.
TEST_CASE("the Newton weights measure each 3-vector against its length and every servo rate against its limit", "[implicit]") {
  const Model m = load("default.yaml");
  Eigen::VectorXd x = initial_state(m), err(x.size()), mag(x.size());
  x *= -1.0;
  const StateLayout& L = m.layout;
  for (const BodySlots* b : {&L.top, &L.bottom}) x.segment<3>(b->pose + 10) << 0.01, -0.002, 0.0;  // turning
  state_magnitudes(m, x, err);
  newton_magnitudes(m, x, mag);
  std::vector<char> vector_slot(x.size(), 0);
  auto check_vector = [&](int o) {
    const double length = x.segment<3>(o).norm();
    REQUIRE(length > 0.0);
    for (int k = 0; k < 3; ++k) {
      CHECK(mag[o + k] == std::max(err[o + k], length));
      vector_slot[o + k] = 1;
    }
  };
  for (int j = 1; j <= L.free_joints; ++j) {
    check_vector(L.joint(j));
    check_vector(L.joint(j) + 3);
  }
  for (const BodySlots* b : {&L.top, &L.bottom}) {
    check_vector(b->pose + 7);
    check_vector(b->pose + 10);
  }
  for (int k = 0; k < L.bottom.surfaces; ++k) {
    const int o = L.bottom.actuator(k) + 1;
    CHECK(mag[o] == std::max(std::abs(x[o]), m.bottom.towfish.surfaces[k].actuator.rate_limit));
    vector_slot[o] = 1;
  }
  for (int i = 0; i < x.size(); ++i)
    if (!vector_slot[i]) CHECK(mag[i] == err[i]);  // the rest as the error test: |x_i|, the RMV's rates at their limits
  // In a steady straight tow a joint's east velocity is near zero: componentwise it would be held to atol.
  const int east = L.joint(L.free_joints / 2) + 4;
  CHECK(std::abs(x[east]) < 1e-3 * mag[east]);
}

// The last step is stretched to end on the run's end rather than leave a sliver, but never past max_step_s:
// case 26 of the default study (its last accepted step was 5.28 s where max_step_s is 5).
TEST_CASE("esdirk3's last step ends the run without passing max_step_s", "[implicit]") {
  const Model m = load("default.yaml", {"simulation.duration_s=200", "vehicle.guidance.turn.start_s=30",
                                        "output.rate_hz=2", "cable.length_m=160",
                                        "towfish.control.depth_setpoint_m=100", "vehicle.guidance.turn.diameter_m=400",
                                        "vehicle.propulsion.governor.rpm_setpoint=2300", "vehicle.fuel.fill=0.9",
                                        "vehicle.tanks.0.fill=0.2"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  CHECK(r.stats.max_step <= m.sim.max_step);
  CHECK(r.history.columns[0].back() == Approx(200.0).margin(1e-9));
}
