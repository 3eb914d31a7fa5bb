// The implicit integrator (esdirk3) and its O(N) Newton matrix: the banded augmented solve against the
// dense Jacobian of the ODE, the ESDIRK's order on closed-form ODEs, and the coupled runs' error against
// tight-tolerance references as the tolerance shrinks.
#include <catch2/catch.hpp>
#include <Eigen/LU>
#include <cmath>

#include "support.hpp"
#include "towsim/coupling/derivative.hpp"
#include "towsim/coupling/newton_matrix.hpp"
#include "towsim/integrate/ode.hpp"

using namespace towsim;
using towsim::test::channel;
using towsim::test::load;

namespace {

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
