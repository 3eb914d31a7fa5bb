#include "towsim/coupling/scratch.hpp"

namespace towsim {

Scratch::Scratch(const Model& model) {
  const std::size_t n = model.cable.link_length.size();
  for (auto* a : {&r, &v, &b, &W_e_self, &W_e_next, &F}) a->assign(n + 1, Eigen::Vector3d::Zero());
  W.assign(n + 1, Eigen::Matrix3d::Zero());
  M.assign(n + 1, Eigen::Matrix3d::Zero());
  G.assign(n + 1, Eigen::Matrix3d::Identity());
  e.assign(n, Eigen::Vector3d::Zero());
  f.assign(n, Eigen::Vector3d::Zero());
  for (auto* a : {&len, &tension, &lower, &diag, &upper, &rhs, &cprime}) a->assign(n, 0.0);
  surface_command.assign(model.layout.surfaces, 0.0);
  deflection.assign(model.layout.surfaces, 0.0);
}

}  // namespace towsim
