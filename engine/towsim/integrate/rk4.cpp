#include "towsim/integrate/ode.hpp"

namespace towsim {

void Rk4::step(OdeSystem& sys, double t, Eigen::Ref<Eigen::VectorXd> x, double h, const Eigen::VectorXd& k1_) {
  tmp_ = x + 0.5 * h * k1_;
  sys.derivative(t + 0.5 * h, tmp_, k2_);
  tmp_ = x + 0.5 * h * k2_;
  sys.derivative(t + 0.5 * h, tmp_, k3_);
  tmp_ = x + h * k3_;
  sys.derivative(t + h, tmp_, k4_);
  x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  sys.evaluations += 3;
  sys.project(t + h, x);
}

void hermite(const Eigen::VectorXd& x0, const Eigen::VectorXd& f0, const Eigen::VectorXd& x1,
             const Eigen::VectorXd& f1, double h, double th, Eigen::VectorXd& out) {
  const double t2 = th * th, t3 = t2 * th;
  out = (2 * t3 - 3 * t2 + 1) * x0 + ((t3 - 2 * t2 + th) * h) * f0 + (-2 * t3 + 3 * t2) * x1 + ((t3 - t2) * h) * f1;
}

}  // namespace towsim
