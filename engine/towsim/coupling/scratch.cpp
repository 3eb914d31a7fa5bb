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
  for (auto [out, slots] : {std::pair{&top_out, &model.layout.top}, std::pair{&bottom_out, &model.layout.bottom}}) {
    out->command.assign(slots->surfaces, 0.0);
    out->deflection.assign(slots->surfaces, 0.0);
  }
  if (model.docked) bottom_out.deflection.assign(model.bottom.towfish.surfaces.size(), 0.0);
}

}  // namespace towsim
