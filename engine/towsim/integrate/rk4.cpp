#include "towsim/integrate/ode.hpp"

namespace towsim {

void Rk4::step(OdeSystem& sys, double t, Eigen::Ref<Eigen::VectorXd> x, double h) {
  sys.derivative(t, x, k1_);
  tmp_ = x + 0.5 * h * k1_;
  sys.derivative(t + 0.5 * h, tmp_, k2_);
  tmp_ = x + 0.5 * h * k2_;
  sys.derivative(t + 0.5 * h, tmp_, k3_);
  tmp_ = x + h * k3_;
  sys.derivative(t + h, tmp_, k4_);
  x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  sys.evaluations += 4;
  sys.project(x);
}

}  // namespace towsim
