#include <cmath>

#include "towsim/integrate/ode.hpp"

namespace towsim {

void Ros2::step(OdeSystem& sys, double t, Eigen::Ref<Eigen::VectorXd> x, double h, const Eigen::VectorXd& f0) {
  const double gamma = 1.0 + 1.0 / std::sqrt(2.0);
  if (h != h_prepared_ || ++age_ >= refresh_) {
    sys.prepare_solve(t, x, gamma * h);
    h_prepared_ = h;
    age_ = 0;
  }
  k1_ = f0;
  sys.solve(k1_);
  tmp_ = x + h * k1_;
  sys.derivative(t + h, tmp_, k2_);
  k2_ -= 2.0 * k1_;
  sys.solve(k2_);
  x += (1.5 * h) * k1_ + (0.5 * h) * k2_;
  sys.evaluations += 1;
  sys.project(t + h, x);
}

}  // namespace towsim
