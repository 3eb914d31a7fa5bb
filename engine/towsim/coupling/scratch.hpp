// Per-thread work arrays of calc_derivative, sized once from the model (nothing allocates in a step),
// plus the quantities of the last evaluation that the recorder reads (tensions, tow forces, controls).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "towsim/coupling/body_eval.hpp"
#include "towsim/coupling/end.hpp"
#include "towsim/model/model.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim {

struct Scratch {
  // Joints 0..N
  std::vector<Eigen::Vector3d> r, v, b, W_e_self, W_e_next, F;
  std::vector<Eigen::Matrix3d> W, M;
  std::vector<Eigen::Matrix3d> G;  ///< implicit-drag blocks per joint (prepare_drag_solve)
  // Links 1..N at [k-1]
  std::vector<Eigen::Vector3d> e, f;
  std::vector<double> len, tension, lower, diag, upper, rhs, cprime;
  // The two ends and what their bodies report
  EndState top, bottom;
  BodyOutputs top_out, bottom_out;
  // Results of the last evaluation
  Eigen::Vector3d tow_force_n = Eigen::Vector3d::Zero();   ///< force of the cable on the top end [N]
  Eigen::Vector3d end_force_n = Eigen::Vector3d::Zero();   ///< force of the cable on the bottom end [N]
  Eigen::Vector3d tow_accel_n = Eigen::Vector3d::Zero();   ///< acceleration of joint 0 [m/s^2]

  explicit Scratch(const Model& model);
};

}  // namespace towsim
