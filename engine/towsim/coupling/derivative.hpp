// The coupled equations of motion: calc_derivative(model, t, x, scratch, xdot).
//
// Order of evaluation: tow point (prescribed) -> towfish pose and controller -> actuators -> link
// geometry and loads -> joint mass matrices -> end-body mobility -> the tension solve -> accelerations.
//
// Each joint j obeys a_j = b_j + W_j (T_{j+1} e_{j+1} - T_j e_j): b_j is its acceleration with the link
// tensions removed, W_j its 3x3 mobility (inverse mass, including the link added mass normal to each
// link). The prescribed tow point has W_0 = 0; the towfish end has W_N = J A^-1 J^T, J the 3x6 map of body
// velocity to tow-point velocity and A the body mass matrix plus the half link lumped on it. Constancy of
// each link length, e_k.(a_k - a_{k-1}) = -(|dv|^2 - (e.dv)^2)/l - 2 beta e.dv - beta^2 (l - L_k) (Baumgarte,
// critically damped at rate beta), is a symmetric tridiagonal system in the N tensions, solved in O(N).
#pragma once
#include <Eigen/Core>

#include "towsim/coupling/scratch.hpp"
#include "towsim/model/model.hpp"

namespace towsim {

void calc_derivative(const Model& model, double t, const Eigen::Ref<const Eigen::VectorXd>& x, Scratch& s,
                     Eigen::Ref<Eigen::VectorXd> xdot);

/// Position of joint j (0..N) in the state x at time t.
Eigen::Vector3d joint_position(const Model& model, double t, const Eigen::Ref<const Eigen::VectorXd>& x, int j);

/// Largest |l_k - L_k| / L_k over the links.
double link_drift(const Model& model, double t, const Eigen::Ref<const Eigen::VectorXd>& x);

/// Kinetic + potential energy of cable and end body (rigid-body mass only; for runs with fluid loads off).
double mechanical_energy(const Model& model, double t, const Eigen::Ref<const Eigen::VectorXd>& x);

/// Renormalises the towfish quaternion (a post-step projection the integrators may call).
void normalize_state(const Model& model, Eigen::Ref<Eigen::VectorXd> x);

}  // namespace towsim
