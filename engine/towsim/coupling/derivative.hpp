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

/// The same equations with the N link tensions given instead of solved for (the DAE form of the
/// implicit integrator's Newton matrix, coupling/newton_matrix.hpp): xdot as calc_derivative computes it
/// with these tensions, and residual[k-1] the length constraint of link k at acceleration level (zero
/// exactly for the tensions that calc_derivative solves for; units of acceleration, m/s^2).
void constrained_derivative(const Model& model, double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& tension, Scratch& s,
                            Eigen::Ref<Eigen::VectorXd> xdot, Eigen::Ref<Eigen::VectorXd> residual);

/// Position of joint j (0..N) in the state x at time t.
Eigen::Vector3d joint_position(const Model& model, double t, const Eigen::Ref<const Eigen::VectorXd>& x, int j);

/// Largest |l_k - L_k| / L_k over the links.
double link_drift(const Model& model, double t, const Eigen::Ref<const Eigen::VectorXd>& x);

/// Kinetic + potential energy of cable and end body (rigid-body mass only; for runs with fluid loads off).
double mechanical_energy(const Model& model, double t, const Eigen::Ref<const Eigen::VectorXd>& x);

/// Linearly implicit drag (for W-methods): prepares, for every cable joint held in x, the block
/// G_j = (I + gh W_j D_j)^-1 of (I - gh J~)^-1, where J~ keeps only each joint's own drag damping
/// D_j = 1/2 (D_j + D_{j+1}) (link damping matrices of its two links, plus a point end body's) acting
/// through its mobility W_j. Every other state is treated explicitly.
void prepare_drag_solve(const Model& model, double t, const Eigen::Ref<const Eigen::VectorXd>& x, double gh,
                        Scratch& s);
/// rhs <- (I - gh J~)^-1 rhs with the blocks of prepare_drag_solve: dv = G_j b_v, dr = b_r + gh dv.
void apply_drag_solve(const Model& model, const Scratch& s, double gh, Eigen::Ref<Eigen::VectorXd> rhs);

/// The magnitudes against which esdirk3's relative tolerance measures the state (OdeSystem::magnitudes):
/// |x_i|, but the tow vehicle's servo rates at least their rate limit. A servo's rate sits near zero in
/// steady flight and swings to its limit in a manoeuvre; against atol alone (1e-6 rad/s, 2e-6 of a 25 deg/s
/// limit) the rudder's held the trials' figure 8 to steps of tenths of a second, with a rejection in six.
/// The towfish's fins keep |x_i|: their rates decide when a marginal towfish rolls over (docs/implicit.md,
/// "Error weights").
void state_magnitudes(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> m);
/// The magnitudes against which esdirk3's Newton iterations measure their corrections
/// (OdeSystem::newton_magnitudes): state_magnitudes, but every 3-vector of the state (a joint's position
/// and velocity, a body's velocity and rates) at least its length, and the towfish's servo rates at least
/// their rate limit too. Componentwise, the near-zero components (the sway of a joint in a straight tow, a
/// joint's heave, a fin's rate between its moves) held each stage's iterations to their atol, 1e-6, where
/// the vector is known to 1e-4 of its length: in the coupled default 2.90 iterations a stage where 2.31
/// now do (docs/implicit.md, "Error weights"). The error test keeps state_magnitudes.
void newton_magnitudes(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> m);

/// Post-step projection: renormalises the towfish quaternion and, marching down from the tow point, puts
/// every joint held in x back at its link's exact length and removes the relative velocity along each
/// link. The last link of a towfish (whose end is the body) is put right by translating the towfish.
void project_state(const Model& model, double t, Eigen::Ref<Eigen::VectorXd> x);

}  // namespace towsim
