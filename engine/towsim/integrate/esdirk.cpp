#include <algorithm>
#include <complex>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "towsim/integrate/ode.hpp"

namespace towsim {

namespace {

// ESDIRK3(2)4L[2]SA (Kennedy & Carpenter 2003, table of ARK3(2)4L[2]SA, implicit part).
constexpr double kGamma = 1767732205903.0 / 4055673282236.0;
constexpr double kA[4][3] = {{0, 0, 0},
                             {kGamma, 0, 0},
                             {2746238789719.0 / 10658868560708.0, -640167445237.0 / 6845629431997.0, 0},
                             {1471266399579.0 / 7840856788654.0, -4482444167858.0 / 7529755066697.0,
                              11266239266428.0 / 11593286722821.0}};
constexpr double kC[4] = {0.0, 2.0 * kGamma, 3.0 / 5.0, 1.0};
// b = the last row of A with gamma (stiffly accurate); bh the embedded second-order weights.
constexpr double kB[4] = {kA[3][0], kA[3][1], kA[3][2], kGamma};
constexpr double kBh[4] = {2756255671327.0 / 12835298489170.0, -10771552573575.0 / 22201958757719.0,
                           9247589265047.0 / 10645013368117.0, 2193209047091.0 / 5459859503100.0};
constexpr int kMaxIterations = 10;
constexpr int kFreshSteps = 4;      // steps that get a new Jacobian each after one failed with an old one

}  // namespace

void StepStats::accept(double h) {
  min_step = accepted == 0 ? h : std::min(min_step, h);
  max_step = std::max(max_step, h);
  ++accepted;
}

std::complex<double> Esdirk32::amplification(std::complex<double> z) {
  std::complex<double> y[4];
  y[0] = 1.0;
  for (int i = 1; i < 4; ++i) {
    std::complex<double> sum = 1.0;
    for (int j = 0; j < i; ++j) sum += z * kA[i][j] * y[j];
    y[i] = sum / (1.0 - z * kGamma);
  }
  return y[3];  // stiffly accurate: the last stage is the solution
}

double Esdirk32::resolving_step(std::complex<double> lambda, double h_max) {
  const double sigma = lambda.real();
  if (!(sigma > 0.0) || !(h_max > 0.0)) return h_max;
  auto resolved = [&](double h) {
    return std::abs(std::log(std::abs(amplification(h * lambda))) - h * sigma) <= 0.1 * h * sigma;
  };
  double h = h_max;
  while (!resolved(h) && h > 1e-9 * h_max) h *= 0.95;
  return h;
}

Esdirk32::Esdirk32(int n, double rtol, double atol)
    : rtol_(rtol),
      atol_(atol),
      newton_tol_(std::max(10.0 * std::numeric_limits<double>::epsilon() / rtol, std::min(0.03, std::sqrt(rtol)))),
      base_(n), z_(n), fz_(n), del_(n), w_(n), wn_(n), err_(n), mag_(n), mag_new_(n), newton_mag_(n) {
  for (auto& k : k_) k.resize(n);
}

double Esdirk32::wnorm(const Eigen::VectorXd& v, const Eigen::VectorXd& w) {
  return std::sqrt((v.array() * w.array()).square().sum() / static_cast<double>(std::max<Eigen::Index>(1, v.size())));
}

void Esdirk32::set_weights(const OdeSystem& sys, const Eigen::VectorXd& x) {
  sys.magnitudes(x, mag_);
  w_ = 1.0 / (atol_ + rtol_ * mag_.array());
  sys.newton_magnitudes(x, newton_mag_);
  wn_ = 1.0 / (atol_ + rtol_ * newton_mag_.array());
}

double Esdirk32::initial_step(OdeSystem& sys, double t, const Eigen::VectorXd& x, const Eigen::VectorXd& f0,
                              double h_max) {
  set_weights(sys, x);
  const double d0 = wnorm(x, w_), d1 = wnorm(f0, w_);
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, h_max);
  z_ = x + h0 * f0;
  sys.derivative(t + h0, z_, fz_);
  ++sys.evaluations;
  del_ = fz_ - f0;
  const double d2 = wnorm(del_, w_) / h0;
  const double big = std::max(d1, d2);
  const double h1 = big <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / big, 1.0 / 3.0);
  return std::min({100.0 * h0, h1, h_max});
}

bool Esdirk32::newton(OdeSystem& sys, double t, double gh) {
  double eta = std::pow(std::max(eta_, std::numeric_limits<double>::epsilon()), 0.8), prev = 0.0;
  for (int it = 0; it < kMaxIterations; ++it) {
    sys.derivative(t, z_, fz_);
    ++sys.evaluations;
    ++stats_.newton_iterations;
    del_ = base_ + gh * fz_ - z_;
    sys.newton_solve(del_);
    z_ += del_;
    const double nd = wnorm(del_, wn_);
    if (!std::isfinite(nd)) return false;
    if (it > 0) {
      const double theta = nd / prev;
      if (theta >= 0.9) return false;
      eta = theta / (1.0 - theta);
      // Slow with a Jacobian from an earlier step: a new one for the next step (with this step's own
      // Jacobian, slowness is the nonlinearity of f and a new one would not help).
      if (!jac_fresh_ && (theta > 0.6 || it >= 4)) jac_stale_ = true;
    }
    prev = nd;
    if (eta * nd <= newton_tol_ || nd == 0.0) {
      eta_ = eta;
      return true;
    }
  }
  return false;
}

void Esdirk32::predict(const Eigen::Ref<const Eigen::VectorXd>& x, double h, int i) {
  if (i == 1) {  // the cubic through the last step's ends, extrapolated; else the first slope's Euler step
    if (prev_valid_)
      hermite(x_prev_, f_prev_, x, k_[0], h_prev_, 1.0 + kC[1] * h / h_prev_, z_);
    else
      z_ = x + (kC[1] * h) * k_[0];
    return;
  }
  // Within the step: x plus the integral from 0 to c_i of the polynomial through the slopes k_j at c_j,
  // j < i (line through two, parabola through three), an interpolation where the extrapolation of the last
  // step's cubic reached past this step's start.
  const double c = kC[i], c1 = kC[1];
  if (i == 2) {
    z_ = x + (h * c) * k_[0] + (h * c * c / (2.0 * c1)) * (k_[1] - k_[0]);
    return;
  }
  const double c2 = kC[2];
  auto integral = [c](double a, double b) { return c * c * c / 3.0 - (a + b) * c * c / 2.0 + a * b * c; };
  const double w0 = integral(c1, c2) / (c1 * c2), w1 = integral(0.0, c2) / (c1 * (c1 - c2)),
               w2 = integral(0.0, c1) / (c2 * (c2 - c1));
  z_ = x + (h * w0) * k_[0] + (h * w1) * k_[1] + (h * w2) * k_[2];
}

bool Esdirk32::try_step(OdeSystem& sys, double t, Eigen::Ref<Eigen::VectorXd> x, double h, const Eigen::VectorXd& f0,
                        double& h_next) {
  if (!sys.has_newton()) throw std::invalid_argument("esdirk3: the system offers no Newton solves");
  set_weights(sys, x);
  if (!jac_valid_ || jac_stale_) {
    sys.newton_jacobian(t, x);
    ++stats_.jacobians;
    jac_valid_ = jac_fresh_ = true;
    jac_stale_ = false;
    gh_factored_ = -1.0;
  }
  const double gh = kGamma * h;
  if (gh != gh_factored_) {
    ++stats_.factorizations;
    if (!sys.newton_factor(gh)) {
      ++stats_.newton_failures;
      ++stats_.rejected;
      gh_factored_ = -1.0;
      h_next = 0.25 * h;
      return false;
    }
    gh_factored_ = gh;
  }
  k_[0] = f0;
  for (int i = 1; i < 4; ++i) {
    base_ = x;
    for (int j = 0; j < i; ++j) base_ += (h * kA[i][j]) * k_[j];
    predict(x, h, i);
    sys.newton_at(t + kC[i] * h, z_);  // the kept J follows the stage, not only the step's start
    if (!newton(sys, t + kC[i] * h, gh)) {
      ++stats_.newton_failures;
      ++stats_.rejected;
      if (!jac_fresh_) {  // first a Jacobian at this step's start, with the same step, and at the next
        jac_stale_ = true;  // few steps' starts too (J changes quickly here)
        fresh_steps_ = kFreshSteps;
        h_next = h;
      } else {  // then half the step, and the steps stay below this one for a while (kinks in f)
        h_next = 0.5 * h;
        h_cap_ = 0.75 * h;
        t_cap_ = t + h;
      }
      return false;
    }
    k_[i] = (z_ - base_) / gh;
  }
  // z_ is the solution (stiffly accurate). Embedded error, filtered.
  err_.setZero();
  for (int i = 0; i < 4; ++i) err_ += (h * (kB[i] - kBh[i])) * k_[i];
  sys.newton_solve(err_);
  sys.magnitudes(z_, mag_new_);
  w_ = 1.0 / (atol_ + rtol_ * mag_.array().max(mag_new_.array()));
  double err = wnorm(err_, w_);
  if (!std::isfinite(err)) err = 1e10;
  double fac = 0.9 * std::pow(std::max(err, 1e-10), -1.0 / 3.0);
  if (err <= 1.0) {
    fac = std::min(fac, 5.0);
    h_next = fac < 1.2 ? h : h * fac;
    if (h_cap_ > 0.0) {
      h_next = std::min(h_next, h_cap_);
      // 2 % a step while the steps have not yet passed the end of the failed one (the kink lies there);
      // past it, the bound is released at 50 % a step.
      h_cap_ *= t + h > t_cap_ ? 1.5 : 1.02;
      if (h_next > h && h_next < 1.2 * h) h_next = h;  // grow in steps of 20 %, not 2 % (a refactoring each)
    }
    x_prev_ = x;
    f_prev_ = f0;
    h_prev_ = h;
    prev_valid_ = true;
    x = z_;
    sys.project(t + h, x);
    stats_.accept(h);
    jac_fresh_ = false;
    if (fresh_steps_ > 0) {
      --fresh_steps_;
      jac_stale_ = true;
    }
    return true;
  }
  ++stats_.rejected;
  h_next = h * std::max(0.2, fac);
  return false;
}

}  // namespace towsim
