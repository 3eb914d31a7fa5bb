#include "towsim/run/stability.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "towsim/coupling/derivative.hpp"
#include "towsim/coupling/newton_matrix.hpp"
#include "towsim/coupling/scratch.hpp"
#include "towsim/model/number_text.hpp"
#include "towsim/run/run.hpp"

namespace towsim {

double Mode::period() const {
  return std::abs(lambda.imag()) > 0.0 ? 2.0 * 3.14159265358979323846 / std::abs(lambda.imag())
                                       : std::numeric_limits<double>::infinity();
}

std::string Mode::text() const {
  std::ostringstream os;
  os << component << ": growth rate " << number_text(lambda.real()) << " 1/s (doubles in "
     << number_text(std::log(2.0) / lambda.real()) << " s)";
  if (std::isfinite(period())) os << ", period " << number_text(period()) << " s";
  return os.str();
}

std::string StabilityReport::text() const {
  if (!computed) return "not computed" + (note.empty() ? std::string() : ": " + note);
  if (unstable.empty()) return "stable";
  std::string out;
  for (const Mode& md : unstable) out += (out.empty() ? "" : "; ") + std::string("unstable mode in ") + md.text();
  return out;
}

double StabilityReport::growth_rate() const {
  if (!computed) return std::numeric_limits<double>::quiet_NaN();
  return unstable.empty() ? 0.0 : unstable.front().lambda.real();
}

double StabilityReport::step_bound(double h_max) const {
  double h = h_max;
  for (const Mode& md : unstable) h = std::min(h, Esdirk32::resolving_step(md.lambda, h_max));
  return h;
}

bool stability_applies(const Model& m) { return m.layout.top.present() || m.layout.bottom.present(); }

StabilityReport linear_stability(const Model& m, double t, const Eigen::VectorXd& x, const StabilityOptions& o) {
  StabilityReport rep;
  if (!stability_applies(m)) {
    rep.note = "no tow vehicle or towfish";
    return rep;
  }
  const int n = m.layout.size;
  const int k = std::min(o.krylov, n);
  if (n == 0 || k < 2) {
    rep.note = "no state to analyse";
    return rep;
  }
  NewtonMatrix nm(m);
  Scratch s(m);
  nm.evaluate(t, x, s);
  nm.turn_to(t, x);
  if (!nm.factor(o.scale)) {
    rep.note = "the Newton matrix is singular";
    return rep;
  }

  // Arnoldi on C = 2 M^-1 - I, modified Gram-Schmidt done twice; a fixed start vector (a run is the same
  // bit for bit every time).
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(n, k + 1), H = Eigen::MatrixXd::Zero(k + 1, k);
  std::uint64_t seed = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < n; ++i) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    V(i, 0) = static_cast<double>(seed >> 11) * 0x1.0p-53 - 0.5;
  }
  V.col(0).normalize();
  Eigen::VectorXd w(n);
  int steps = k;
  for (int j = 0; j < k; ++j) {
    w = V.col(j);
    nm.solve(w);
    w = 2.0 * w - V.col(j);
    for (int pass = 0; pass < 2; ++pass)
      for (int i = 0; i <= j; ++i) {
        const double hij = V.col(i).dot(w);
        H(i, j) += hij;
        w -= hij * V.col(i);
      }
    H(j + 1, j) = w.norm();
    if (!(H(j + 1, j) > 1e-14)) {  // an invariant subspace: its Ritz values are exact
      steps = j + 1;
      break;
    }
    V.col(j + 1) = w / H(j + 1, j);
  }

  Eigen::EigenSolver<Eigen::MatrixXd> es(H.topLeftCorner(steps, steps));
  if (es.info() != Eigen::Success) {
    rep.note = "the Hessenberg eigenvalue solve failed";
    return rep;
  }
  rep.computed = true;
  // J u by central differences of the equations themselves: each candidate mode is checked against the
  // dynamics, not only against the Newton matrix that found it. The Ritz test below says how well a pair
  // solves the Newton matrix's problem; on fine cables it passed pairs that are no modes of the equations
  // (3 to 6 1/s on 2 000 links, which no run grew; why that matrix gives them is not yet known).
  Eigen::VectorXd f_plus(n), f_minus(n);
  const auto jacobian_times = [&](const Eigen::VectorXd& u) -> Eigen::VectorXd {
    const double un = u.norm();
    if (!(un > 0.0)) return Eigen::VectorXd::Zero(n);
    const double eps = 1e-7 * std::max(1.0, x.norm()) / un;
    calc_derivative(m, t, x + eps * u, s, f_plus);
    calc_derivative(m, t, x - eps * u, s, f_minus);
    return (f_plus - f_minus) / (2.0 * eps);
  };
  const double beta = steps < k || steps == n ? 0.0 : H(steps, steps - 1);
  for (int i = 0; i < steps; ++i) {
    const std::complex<double> mu = es.eigenvalues()[i];
    if (std::abs(mu + 1.0) < 1e-12) continue;  // lambda at infinity
    const Eigen::VectorXcd y = es.eigenvectors().col(i);
    const double residual = beta * std::abs(y[steps - 1]) / y.norm();
    const std::complex<double> lambda = (mu - 1.0) / (o.scale * (mu + 1.0));
    if (residual > o.tolerance * std::abs(mu)) continue;
    if (lambda.real() <= o.threshold || lambda.imag() < 0.0) continue;  // one of each conjugate pair
    const Eigen::VectorXcd shape = V.leftCols(steps).cast<std::complex<double>>() * y;
    const Eigen::VectorXcd Jv = jacobian_times(shape.real()).cast<std::complex<double>>() +
                                std::complex<double>(0.0, 1.0) * jacobian_times(shape.imag()).cast<std::complex<double>>();
    if ((Jv - lambda * shape).norm() > o.dynamics_tolerance * std::abs(lambda) * shape.norm()) continue;
    Eigen::Index big = 0;
    shape.cwiseAbs().maxCoeff(&big);
    rep.unstable.push_back({lambda, state_component(m, static_cast<int>(big))});
  }
  std::sort(rep.unstable.begin(), rep.unstable.end(),
            [](const Mode& a, const Mode& b) { return a.lambda.real() > b.lambda.real(); });
  return rep;
}

}  // namespace towsim
