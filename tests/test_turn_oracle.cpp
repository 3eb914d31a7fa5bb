// The steady circular turn of a towed cable and sphere against an independent continuous solution.
// Behind a tow point on a circle of radius R at speed U, the cable and its end body settle into a rigid
// rotation at w = U / R about the circle's vertical axis. In axes rotating with it the shape is static:
// every point at r moves at v = Omega x r and accelerates at a = Omega x (Omega x r) (the Coriolis term
// vanishes with the relative velocity). Along the arc length s from the body up, with t = dr/ds and the
// tension vector P = T t,
//   dP/ds = mu a + m_a (a - (a.t) t) - f_drag - q e_z,   f_drag = 1/2 rho d (C_n |u_n| u_n + C_t pi |u_t| u_t),
// u = -v the flow past the cable (docs/config.md's loads; the added mass acts normal to the cable), and at
// the sphere P(0) = (m + m_a) a_b - W e_z + 1/2 rho C_d A |v_b| v_b. The body's position (radius, phase,
// depth) is shot so that the top lands on the tow point; the straight tow (a = 0) is the continuation's
// start. This is the continuous cable, integrated by RK4 in arc length, not towsim's lumped links.
#include <catch2/catch.hpp>
#include <Eigen/Dense>
#include <cmath>

#include "support.hpp"
#include "towsim/physics/tow_point.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;

namespace {

using V3 = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

struct SteadyTurn {
  double rho, U, R, L, z0;  // R = 0: the straight tow
  double mu, ma, q, Cn, Ct, d;
  double M, W, CdA;  // the sphere: mass plus added mass, wet weight, C_d A

  V3 omega() const { return {0.0, 0.0, R > 0.0 ? U / R : 0.0}; }  // starboard: clockwise from above, +z down
  V3 velocity(const V3& r) const { return R > 0.0 ? V3(omega().cross(r)) : V3(U, 0.0, 0.0); }
  V3 acceleration(const V3& r) const { return R > 0.0 ? V3(omega().cross(velocity(r))) : V3::Zero(); }
  V3 tow_point() const { return {R, 0.0, z0}; }  // (0, 0, z0) straight

  // d(r, P)/ds
  Eigen::Matrix<double, 6, 1> rhs(const Eigen::Matrix<double, 6, 1>& y) const {
    const V3 r = y.head<3>(), P = y.tail<3>();
    const V3 t = P.normalized(), a = acceleration(r), u = -velocity(r);
    const double ut = u.dot(t);
    const V3 un = u - ut * t;
    const V3 drag = 0.5 * rho * d * (Cn * un.norm() * un + Ct * kPi * std::abs(ut) * ut * t);
    Eigen::Matrix<double, 6, 1> out;
    out.head<3>() = t;
    out.tail<3>() = mu * a + ma * (a - a.dot(t) * t) - drag - V3(0.0, 0.0, q);
    return out;
  }
  V3 body(const V3& x) const {  // the unknowns: (radius, phase, depth) in the turn, (x, y, z) straight
    return R > 0.0 ? V3(x[0] * std::cos(x[1]), x[0] * std::sin(x[1]), x[2]) : x;
  }
  // The cable from the body up, RK4 in n steps of arc length: (r, P) at the top.
  Eigen::Matrix<double, 6, 1> top(const V3& x, int n) const {
    const V3 rb = body(x), vb = velocity(rb);
    Eigen::Matrix<double, 6, 1> y;
    y.head<3>() = rb;
    y.tail<3>() = M * acceleration(rb) - V3(0.0, 0.0, W) + 0.5 * rho * CdA * vb.norm() * vb;
    const double h = L / n;
    for (int k = 0; k < n; ++k) {
      const auto k1 = rhs(y), k2 = rhs(y + 0.5 * h * k1), k3 = rhs(y + 0.5 * h * k2), k4 = rhs(y + h * k3);
      y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return y;
  }
  // Newton on the top's miss of the tow point, with a finite-difference Jacobian.
  V3 shoot(V3 x, int n) const {
    for (int it = 0; it < 50; ++it) {
      const V3 miss = top(x, n).head<3>() - tow_point();
      if (miss.norm() < 1e-10) return x;
      Eigen::Matrix3d J;
      for (int j = 0; j < 3; ++j) {
        V3 xp = x;
        const double dx = 1e-7 * std::max(1.0, std::abs(x[j]));
        xp[j] += dx;
        J.col(j) = (top(xp, n).head<3>() - tow_point() - miss) / dx;
      }
      x -= J.fullPivLu().solve(miss);
    }
    FAIL("the shooting did not converge");
    return x;
  }
};

// The turn of radius R, reached from the straight tow by shrinking the radius geometrically.
V3 solve_turn(SteadyTurn c, int n) {
  const double R = c.R;
  c.R = 0.0;
  const V3 straight = c.shoot(V3(-0.95 * c.L, 0.0, 0.2 * c.L), n);
  const double layback = -straight.x();
  V3 x;
  const int steps = 25;
  const double R0 = 50.0 * R + 20.0 * c.L;
  for (int k = 0; k < steps; ++k) {
    c.R = R0 * std::pow(R / R0, double(k) / (steps - 1));
    if (k == 0) x = V3(std::hypot(c.R, layback), -std::atan2(layback, c.R), straight.z());
    x = c.shoot(x, n);
  }
  return x;
}

SteadyTurn from_model(const Model& m) {
  const Cable& cb = m.cable;
  const SphereBody& s = m.bottom.sphere;
  return {m.env.rho, m.tow.speed, m.tow.turn_radius, cb.scope(), m.tow.start_n.z(),
          cb.mass_per_length, cb.added_mass_per_length, cb.wet_weight_per_length,
          cb.loading.normal_drag_coeff, cb.loading.tangential_drag_coeff, cb.diameter,
          s.mass + s.added_mass, s.wet_weight, s.drag_coeff * s.area};
}

}  // namespace

TEST_CASE("steady turn: the cable and sphere settle on the rotating-frame continuous solution", "[oracle][cable][turn]") {
  for (const double diameter : {250.0, 500.0}) {
    INFO("turn diameter " << diameter << " m");
    const Model m = load("oracles/steady_turn.yaml", {"tow_point.turn.diameter_m=" + std::to_string(diameter)});
    REQUIRE(m.tow.turn_sign == 1.0);
    SteadyTurn c = from_model(m);
    // The oracle is converged: 200 and 400 RK4 steps agree to 1e-9 of the body's radius (fourth order).
    const V3 x = solve_turn(c, 400), x_coarse = solve_turn(c, 200);
    REQUIRE(std::abs(x[0] - x_coarse[0]) < 1e-6);
    const Eigen::Matrix<double, 6, 1> y = c.top(x, 400);
    const double T_top = y.tail<3>().norm();

    const RunResult r = run_simulation(m, initial_state(m));
    REQUIRE(r.status.code == RunStatus::Code::ok);
    const double t_end = m.sim.duration;
    // 620 s of turning at w = U / R: 4 turns at 250 m, 2 at 500 m; towsim's state over the last minute
    // is steady to below 1e-4 N and 1e-4 m (measured at 250 m: 1e-5 m).
    const TowPointState tp = tow_point(m.tow, t_end);
    const V3 centre = tp.p + m.tow.turn_radius * V3(-tp.v.y(), tp.v.x(), 0.0).normalized();
    const V3 rb = r.final_state.segment<3>(m.layout.joint(m.layout.free_joints));
    const V3 rel = rb - centre, tow_rel = tp.p - centre;
    const double radius = std::hypot(rel.x(), rel.y());
    // The body's phase behind the tow point about the centre (positive: it trails).
    const double lag = std::atan2(tow_rel.x() * rel.y() - tow_rel.y() * rel.x(), tow_rel.x() * rel.x() + tow_rel.y() * rel.y());
    const double oracle_lag = -x[1];
    INFO("oracle: T_top " << T_top << " N, radius " << x[0] << " m, lag " << oracle_lag * 180 / kPi
                          << " deg, depth " << x[2] << " m");
    INFO("towsim: T_top " << channel(r, "tension_top").back() << " N, radius " << radius << " m, lag "
                          << -lag * 180 / kPi << " deg, depth " << rb.z() << " m");
    // Tolerances: towsim's 2 m links differ from the continuous cable at O(L_k^2), measured 2e-3 m of the
    // body's radius and 2e-3 m of its depth at 100 links (second order: 5e-4 m at 200), and its error
    // control (rtol 1e-4) leaves about 1e-5 of the top tension. Each check is about 5 times that, while
    // leaving out any one term of the loads moves these by more: the cable's added mass 0.03 m of radius
    // and 1.3 N, its mass inertia 0.16 m and 4 N, the sphere's added mass 0.18 m and 7 N.
    CHECK(channel(r, "tension_top").back() == Approx(T_top).epsilon(1e-4));
    CHECK(radius == Approx(x[0]).margin(0.01));
    CHECK(rb.z() == Approx(x[2]).margin(0.01));
    CHECK(-lag == Approx(oracle_lag).margin(1e-4));
    CHECK(channel(r, "speed_through_water").back() == Approx(x[0] * c.U / c.R).epsilon(1e-4));
  }
}
