// Rigid links and integrators (ORACLES.md 4): energy conservation with fluid loads off and its convergence
// order, link-length drift, RK4 order and DOPRI5 tolerance on closed-form ODEs, Newton's third law at the
// tow points, and a diverging run stopped with its reason.
#include <catch2/catch.hpp>
#include <cmath>

#include "support.hpp"
#include "towsim/coupling/derivative.hpp"
#include "towsim/integrate/ode.hpp"
#include "towsim/physics/towfish_loads.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;

namespace {

// x'' = -x, x(0) = 1: x(t) = cos t.
struct Oscillator : OdeSystem {
  int size() const override { return 2; }
  void derivative(double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> d) override {
    d[0] = x[1];
    d[1] = -x[0];
  }
};

double rk4_error(double h) {
  Oscillator sys;
  Rk4 rk(2);
  Eigen::VectorXd x(2), f(2);
  x << 1.0, 0.0;
  const int n = static_cast<int>(std::lround(10.0 / h));
  for (int i = 0; i < n; ++i) {
    sys.derivative(i * h, x, f);
    rk.step(sys, i * h, x, h, f);
  }
  return std::abs(x[0] - std::cos(10.0));
}

double energy_drift(double step) {
  const Model m = load("oracles/energy_pendulum.yaml", {"simulation.step_s=" + std::to_string(step)});
  const Eigen::VectorXd x0 = initial_state(m);
  const RunResult r = run_simulation(m, x0);
  REQUIRE(r.status.code == RunStatus::Code::ok);
  return std::abs(mechanical_energy(m, m.sim.duration, r.final_state) - mechanical_energy(m, 0.0, x0));
}

// Stiff linear system y' = A y, A = [-1000 999; 0 -1], y(0) = (1, 1): exact y1 = y2 = exp(-t).
// It offers J~ = Jt (any 2x2) through prepare_solve / solve.
struct StiffLinear : OdeSystem {
  Eigen::Matrix2d A, Jt;
  double gh = 0.0;
  StiffLinear() {
    A << -1000.0, 999.0, 0.0, -1.0;
    Jt = A;
  }
  int size() const override { return 2; }
  void derivative(double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> d) override {
    d = A * x;
  }
  void prepare_solve(double, const Eigen::Ref<const Eigen::VectorXd>&, double g) override { gh = g; }
  void solve(Eigen::Ref<Eigen::VectorXd> r) override {
    r = (Eigen::Matrix2d::Identity() - gh * Jt).lu().solve(Eigen::Vector2d(r));
  }
};

double ros2_error(OdeSystem& sys, Eigen::VectorXd x, double h, double T, double exact) {
  Ros2 ros(sys.size());
  Eigen::VectorXd f(sys.size());
  const int n = static_cast<int>(std::lround(T / h));
  for (int i = 0; i < n; ++i) {
    sys.derivative(i * h, x, f);
    ros.step(sys, i * h, x, h, f);
  }
  return std::abs(x[0] - exact);
}

}  // namespace

TEST_CASE("ROS2 is second order for any J~ and stable far past the explicit limit", "[integrator]") {
  // J~ = 0 is Heun's method: on the oscillator the error falls 4-fold when the step halves.
  Oscillator osc;
  const Eigen::Vector2d x_osc(1.0, 0.0);
  const double a = ros2_error(osc, x_osc, 0.02, 10.0, std::cos(10.0)), b = ros2_error(osc, x_osc, 0.01, 10.0, std::cos(10.0));
  CHECK(a / b == Approx(4.0).margin(0.3));
  // Stiff system at lambda h = 100: explicit (J~ = 0) blows up, the exact J~ is accurate and second order.
  StiffLinear s;
  const Eigen::Vector2d x0(1.0, 1.0);
  const double exact = std::exp(-2.0);
  s.Jt.setZero();
  CHECK(!(ros2_error(s, x0, 0.1, 2.0, exact) < 1.0));
  s.Jt = s.A;
  const double e1 = ros2_error(s, x0, 0.1, 2.0, exact), e2 = ros2_error(s, x0, 0.05, 2.0, exact);
  CHECK(e1 < 5e-3);  // second order at h = 0.1: about 2 % of y(2) = 0.135
  CHECK(e1 / e2 == Approx(4.0).margin(0.6));
  // Only the stiff diagonal term, and at half its size (the cable's local drag Jacobian is of this kind):
  // still stable and within a few times the exact-J~ error.
  s.Jt << -500.0, 0.0, 0.0, 0.0;
  CHECK(ros2_error(s, x0, 0.1, 2.0, exact) < 1e-2);
}

TEST_CASE("ROS2 with implicit cable drag settles the perturbed tow on the oracle at h = 0.1 s", "[integrator][oracle]") {
  // RK4 is unstable on this cable above h ~ 0.07 s (the drag time constant of the light bottom joints).
  const Model m = load("oracles/steady_tow_1000m.yaml",
                       {"initial.shape=straight", "initial.angle_deg=30", "simulation.integrator=ros2",
                        "simulation.step_s=0.1", "simulation.jacobian_refresh_steps=8", "output.rate_hz=0.1"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  CHECK(channel(r, "tension_top").back() == Approx(12113.22).epsilon(1e-3));
  CHECK(channel(r, "depth").back() == Approx(329.44).epsilon(5e-3));
  // The projection (one Newton step a step) leaves 3/8 of the squared drift of one step: largest in the
  // violent first steps (about 1e-3 before projection), below 1e-6 after.
  CHECK(r.max_drift < 1e-6);
  CHECK(link_drift(m, m.sim.duration, r.final_state) < 1e-12);
}

TEST_CASE("RK4 error falls 16-fold when the step halves", "[integrator]") {
  const double e1 = rk4_error(0.1), e2 = rk4_error(0.05), e3 = rk4_error(0.025);
  // Asymptotic ratio 2^4 = 16; 14..18 allows the O(h^5) term at h = 0.1.
  CHECK(e1 / e2 == Approx(16.0).margin(2.0));
  CHECK(e2 / e3 == Approx(16.0).margin(2.0));
}

TEST_CASE("DOPRI5 meets its tolerance on a closed-form ODE", "[integrator]") {
  for (double tol : {1e-4, 1e-7}) {
    Oscillator sys;
    Dopri5 dp(2, tol, tol);
    Eigen::VectorXd x(2);
    x << 1.0, 0.0;
    double t = 0.0, h = 0.01, h_next = h;
    while (t < 10.0 - 1e-12) {
      h = std::min(h, 10.0 - t);
      if (dp.try_step(sys, t, x, h, h_next)) t += h;
      h = h_next;
    }
    // Global error of a locally controlled method: within a small multiple of the tolerance over 1.6 periods.
    CHECK(std::abs(x[0] - std::cos(10.0)) < 20 * tol);
  }
}

TEST_CASE("DOPRI5's next first stage is f at the projected state, not at the state before its projection", "[integrator]") {
  // The oscillator with a projection onto the unit circle: after each step the state is moved, and the
  // last stage (f before the move) may no longer serve as the next step's first.
  struct Projected : Oscillator {
    void project(double, Eigen::Ref<Eigen::VectorXd> x) override { x.normalize(); }
  } sys;
  Dopri5 dp(2, 1e-3, 1e-3);
  Eigen::VectorXd x(2), f(2);
  x << 1.0, 0.0;
  double t = 0.0, h = 0.5, h_next = h;
  for (int k = 0; k < 5; ++k) {
    if (dp.try_step(sys, t, x, h, h_next)) t += h;
    h = h_next;
    sys.derivative(t, x, f);
    CHECK((dp.end_derivative() - f).norm() == 0.0);
  }
  // Without a projection the last stage is reused as it is: also f at the step's end, exactly.
  Oscillator plain;
  Dopri5 dq(2, 1e-3, 1e-3);
  x << 1.0, 0.0;
  t = 0.0;
  h = 0.5;
  const long before = plain.evaluations;
  for (int k = 0; k < 5; ++k) {
    if (dq.try_step(plain, t, x, h, h_next)) t += h;
    h = h_next;
    plain.derivative(t, x, f);
    CHECK((dq.end_derivative() - f).norm() == 0.0);
  }
  CHECK(plain.evaluations - before == 1 + 5 * 6);  // one first stage, then six a step: first same as last
}

TEST_CASE("with fluid loads off, cable + body energy is conserved at RK4's order", "[oracle][integrator]") {
  // Baumgarte stabilisation is off in this config (it is not conservative), so drift is integration error.
  const double d1 = energy_drift(0.004), d2 = energy_drift(0.002);
  const Model m = load("oracles/energy_pendulum.yaml");
  const double scale = std::abs(mechanical_energy(m, 0.0, initial_state(m)));
  INFO("energy drift " << d1 << " J at 4 ms, " << d2 << " J at 2 ms; energy scale " << scale << " J");
  CHECK(d2 / scale < 1e-6);
  // Fourth order: ratio 16 asymptotically; > 10 allows the rounding floor of the finer run.
  CHECK(d1 / d2 > 10.0);
}

TEST_CASE("link lengths stay constant under constraint stabilisation", "[oracle][cable]") {
  // A violent start: the towfish released from a straight 20 deg cable into a 10 kn tow and a turn. The
  // projection holds the links from the tow point down; the last link (its end is the body) relies on the
  // Baumgarte terms. Bound: 1e-5 of a link length.
  const Model m = load("prescribed.yaml", {"initial.shape=straight", "initial.angle_deg=20", "simulation.duration_s=120",
                                        "tow_point.turn.start_s=20"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::ok);
  CHECK(r.max_drift < 1e-5);
  CHECK(link_drift(m, m.sim.duration, r.final_state) < 1e-6);
}

TEST_CASE("Newton's third law: the cable's momentum balance closes at every evaluation", "[oracle][cable]") {
  // Fluid loads off, so each joint's force is its weight plus tensions; internal tensions must cancel:
  // sum_j m_j a_j = sum_j W_j + f_vehicle_on_cable + f_body_on_cable.
  const Model m = load("oracles/energy_pendulum.yaml", {"end_body.type=none"});
  const Eigen::VectorXd x = initial_state(m);
  Scratch s(m);
  Eigen::VectorXd xd(m.layout.size);
  calc_derivative(m, 0.0, x, s, xd);
  Eigen::Vector3d lhs = Eigen::Vector3d::Zero(), weight = Eigen::Vector3d::Zero();
  const int N = m.layout.links;
  for (int j = 0; j <= N; ++j) {
    const double mj = 0.5 * m.cable.mass_per_length *
                      ((j >= 1 ? m.cable.link_length[j - 1] : 0.0) + (j < N ? m.cable.link_length[j] : 0.0));
    const double wj = mj / m.cable.mass_per_length * m.cable.wet_weight_per_length;
    const Eigen::Vector3d a = j == 0 ? s.tow_accel_n : Eigen::Vector3d(xd.segment<3>(m.layout.joint(j) + 3));
    lhs += mj * a;
    weight.z() += wj;
  }
  // f on the cable from the vehicle is minus the cable's force on the vehicle; the free end has no body.
  const Eigen::Vector3d rhs = weight - s.tow_force_n;
  CHECK((lhs - rhs).norm() < 1e-9 * weight.norm());
  // And with a towfish, away from equilibrium: the body obeys M nudot = tau + J^T f_cable, where f_cable is
  // the force the cable reports on it (the same force, with opposite sign, accelerates the last joint).
  const Model mf = load("prescribed.yaml");
  Eigen::VectorXd xf = trim(mf).x;
  const int o = mf.layout.bottom.pose;
  xf.segment<6>(o + 7) += (Vec6() << 0.3, -0.2, 0.4, 0.05, -0.08, 0.1).finished();
  Scratch sf(mf);
  Eigen::VectorXd df(mf.layout.size);
  calc_derivative(mf, 0.0, xf, sf, df);
  const Towfish& f = mf.bottom.towfish;
  const Vec6 tau = towfish_loads(f, mf.env, sf.bottom.pose.R, xf.segment<6>(o + 7), sf.bottom_out.deflection.data());
  Vec6 cable = Vec6::Zero();
  const Eigen::Vector3d f_b = sf.bottom.pose.R.transpose() * sf.end_force_n;
  cable.head<3>() = f_b;
  cable.tail<3>() = f.tow_point_b.cross(f_b);
  const Vec6 residual = f.mass_total * df.segment<6>(o + 7) - tau - cable;
  CHECK(residual.norm() < 1e-8 * (tau.norm() + cable.norm()));
}

TEST_CASE("a run with an absurd time step is stopped and reported", "[integrator][failure]") {
  const Model m = load("oracles/steady_tow_1000m.yaml", {"simulation.step_s=5", "simulation.duration_s=600",
                                                         "initial.shape=straight", "initial.angle_deg=30"});
  const RunResult r = run_simulation(m, initial_state(m));
  REQUIRE(r.status.code == RunStatus::Code::diverged);
  CHECK(r.status.time < 600.0);
  CHECK(!r.status.component.empty());
  CHECK(!r.status.reason.empty());
  INFO(r.status.str());
  // The recorded history stops before the failure and holds only finite numbers.
  for (const auto& col : r.history.columns)
    for (double v : col) REQUIRE(std::isfinite(v));
}
