#include <algorithm>
#include <cmath>

#include "towsim/integrate/ode.hpp"

namespace towsim {

Dopri5::Dopri5(int n, double rtol, double atol)
    : rtol_(rtol), atol_(atol), k1_(n), k2_(n), k3_(n), k4_(n), k5_(n), k6_(n), k7_(n), tmp_(n), xnew_(n) {}

bool Dopri5::try_step(OdeSystem& sys, double t, Eigen::Ref<Eigen::VectorXd> x, double h, double& h_next) {
  // Butcher tableau of Dormand & Prince (1980).
  constexpr double a21 = 1.0 / 5, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45, a42 = -56.0 / 15,
                   a43 = 32.0 / 9, a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729, a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                   a64 = 49.0 / 176, a65 = -5103.0 / 18656, b1 = 35.0 / 384, b3 = 500.0 / 1113,
                   b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  if (!fsal_valid_) {
    sys.derivative(t, x, k1_);
    ++sys.evaluations;
    fsal_valid_ = true;
  }
  tmp_ = x + h * a21 * k1_;
  sys.derivative(t + h / 5, tmp_, k2_);
  tmp_ = x + h * (a31 * k1_ + a32 * k2_);
  sys.derivative(t + 3 * h / 10, tmp_, k3_);
  tmp_ = x + h * (a41 * k1_ + a42 * k2_ + a43 * k3_);
  sys.derivative(t + 4 * h / 5, tmp_, k4_);
  tmp_ = x + h * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
  sys.derivative(t + 8 * h / 9, tmp_, k5_);
  tmp_ = x + h * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
  sys.derivative(t + h, tmp_, k6_);
  xnew_ = x + h * (b1 * k1_ + b3 * k3_ + b4 * k4_ + b5 * k5_ + b6 * k6_);
  sys.derivative(t + h, xnew_, k7_);
  sys.evaluations += 6;

  // Scaled RMS error of the embedded fourth-order solution.
  tmp_ = h * (e1 * k1_ + e3 * k3_ + e4 * k4_ + e5 * k5_ + e6 * k6_ + e7 * k7_);
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double sc = atol_ + rtol_ * std::max(std::abs(x[i]), std::abs(xnew_[i]));
    sum += (tmp_[i] / sc) * (tmp_[i] / sc);
  }
  err_ = std::sqrt(sum / static_cast<double>(std::max<Eigen::Index>(1, x.size())));
  if (!std::isfinite(err_)) err_ = 1e10;

  // PI controller (beta = 0.04), factor limited to [0.2, 10], safety 0.9.
  constexpr double kSafety = 0.9, kAlpha = 0.2 - 0.04 * 0.75, kBeta = 0.04;
  if (err_ <= 1.0) {
    const double fac = err_ == 0.0 ? 10.0 : kSafety * std::pow(err_, -kAlpha) * std::pow(err_prev_, kBeta);
    h_next = h * std::clamp(fac, 0.2, 10.0);
    err_prev_ = std::max(err_, 1e-4);
    x = xnew_;
    sys.project(t + h, x);
    // First same as last: k7 is f at the step's end, unless the projection moved the state off it. With a
    // cable or a body it nearly always does (links rescaled, quaternions normalised), so such runs take 7
    // evaluations a step, not 6: the price of starting each step from f at the state it starts from.
    if ((x.array() == xnew_.array()).all()) {
      k1_ = k7_;
    } else {
      sys.derivative(t + h, x, k1_);
      ++sys.evaluations;
    }
    return true;
  }
  h_next = h * std::max(0.2, kSafety * std::pow(err_, -kAlpha));
  return false;
}

}  // namespace towsim
