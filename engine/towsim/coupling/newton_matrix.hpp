// The Newton matrix (I - gh J) of the coupled equations for implicit integrators, factored in O(N).
//
// calc_derivative solves the link tensions inside f, so the Jacobian J = df/dx of the ODE is dense in the
// joints (each tension depends on every joint through the tridiagonal solve). The same J is the Schur
// complement of a banded matrix: with u = (x, T) and the residual R(u) = (xdot(x, T), c(x, T)) of
// constrained_derivative (c the links' length constraints at acceleration level, solved by T(x)),
//
//   [ I - gh F_x   -gh F_T ] [dx]   [rhs]          (I - gh J) dx = rhs,  J = F_x - F_T C_T^-1 C_x,
//   [  gh C_x       gh C_T ] [dT] = [ 0 ]   gives
//
// exactly. Every block of R is local: a joint's acceleration depends on its two neighbours and its two
// links' tensions, a link's constraint on four joints and three tensions, a body on itself, its end
// joint's neighbour and its end link's tension. Ordered joint by joint with each link's tension before its
// lower joint and the bodies at the ends of the chain (top body, T_1, joint 1, T_2, joint 2, ..., T_N,
// bottom body), the augmented matrix is banded: half-bandwidths about 20 for a cable with point ends,
// about the body block's size (30-40) with a tow vehicle or a towfish. Its Jacobian is taken by forward
// differences, columns whose rows do not overlap perturbed together (Curtis, Powell & Reid; about 30
// evaluations of R for a cable with point ends, the largest body block's size plus a few with bodies,
// whatever N), and
// factored by banded LU with partial pivoting. The constraint rows are scaled by gh so that both row
// kinds have the same magnitude; that does not change the solution.
//
// The joints' positions are eliminated before the factorization. A joint's position rows are exactly
// d(r_j)/dt = v_j, so their rows of the Newton matrix are dr_j - gh dv_j = b_r, i.e. dr_j = b_r + gh dv_j.
// Put into every other row, the column of r_j moves onto the right-hand side with b_r and into the column
// of v_j with gh: K(i, v_j) = M(i, v_j) + gh M(i, r_j), b'_i = b_i - M(i, r_j) b_r. The system that is
// factored has the velocities, tensions and bodies only: 4 unknowns per link where there were 7, and the
// cable's half-bandwidths fall from 13 to 7 (the bodies' blocks keep theirs). For the coupled default a
// factorization now takes 45 % of the instructions it took and a solve 52 % (callgrind). The result is
// the augmented system's solution with its position rows exact rather than differenced (the
// dense-Jacobian test checks it); the steps of a run are the same, step for step.
//
// Yaw symmetry. The equations are unchanged by a rotation about the vertical: NED positions and velocities
// (joints, body origins) rotate, body attitudes are premultiplied by the yaw rotation, and everything in
// body axes, the tensions and the control and guidance states stay (a heading command shifts, so its
// perturbations stay). With Q that linear map, f(Q x) = Q f(x), so J(Q x) = Q J(x) Q^T and
// (I - gh J(Q x))^-1 = Q (I - gh J(x))^-1 Q^T. A Jacobian kept from an earlier step is therefore turned by
// the system's heading change since it was evaluated (the top body's yaw, or the prescribed tow point's
// course) before it is used: in a steady turn it stays exact, where unturned it went stale within a few
// steps. A current, waypoint lines and fixed heading targets break the symmetry; that only makes a kept
// Jacobian less exact, which costs Newton iterations, never accuracy.
//
// The colours' evaluations are independent (each a pure function of t and its perturbed u), so with a
// shared loop (share(), parallel/shared_loop.hpp) they are shared out over its members, each with its own
// Scratch and vectors: on two threads the run's thread and the recorder's, which takes colours between
// its samples. Every column is computed from the same inputs on any thread, so the Jacobian, and the run,
// are the same bit for bit whatever the thread count. Only for a run that is the whole job (towsim run
// -j): a study's cases are already one per oneTBB worker, and a study never asks for threads here.
#pragma once
#include <Eigen/Core>
#include <utility>
#include <vector>

#include "towsim/coupling/scratch.hpp"
#include "towsim/integrate/band_lu.hpp"
#include "towsim/model/model.hpp"
#include "towsim/parallel/shared_loop.hpp"

namespace towsim {

class NewtonMatrix {
 public:
  explicit NewtonMatrix(const Model& model);
  /// Shares the Jacobian's colour evaluations out over the loop's members (one work area each); nullptr:
  /// all on the calling thread. The loop outlives this matrix's evaluations.
  void share(SharedLoop* loop);
  /// Jacobian of R at (t, x) and the tensions that calc_derivative solves for there. Returns the number of
  /// evaluations of the equations it used.
  int evaluate(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Scratch& s);
  /// Factors the augmented matrix for this gh with the last evaluated Jacobian; false if singular.
  bool factor(double gh);
  /// Turns the kept Jacobian to the heading of (t, x) for the solves that follow (yaw symmetry, above).
  void turn_to(double t, const Eigen::Ref<const Eigen::VectorXd>& x);
  /// rhs <- (I - gh J)^-1 rhs, with J turned to the heading of the last turn_to.
  void solve(Eigen::Ref<Eigen::VectorXd> rhs);
  /// The factored (reduced) system: its half-bandwidths and size.
  int lower() const { return rkl_; }
  int upper() const { return rku_; }
  int size() const { return nr_; }
  int colours() const { return static_cast<int>(colours_.size()); }
  int threads() const { return static_cast<int>(work_.size()); }

 private:
  const Model& m_;
  int n_ = 0, nt_ = 0, na_ = 0, kl_ = 0, ku_ = 0;
  std::vector<int> pos_state_, pos_tension_;  ///< augmented index of state i, of the tension of link k
  std::vector<char> is_constraint_;           ///< per augmented index
  struct Pair {
    int i, j;
  };
  std::vector<Pair> turned_;       ///< state pairs that the yaw rotation turns
  std::vector<Pair> turned_half_;  ///< a quaternion's pairs, turned by half the angle
  double heading_ = 0.0;      ///< the system's heading where the Jacobian was evaluated [rad]
  double delta_ = 0.0;        ///< the heading change since, which the solves turn by [rad]
  double cos_ = 1.0, sin_ = 0.0, cos_half_ = 1.0, sin_half_ = 0.0;  ///< of delta_ and delta_ / 2
  void rotate(Eigen::Ref<Eigen::VectorXd> v, double sign) const;   ///< by sign * delta_
  std::vector<std::vector<std::pair<int, int>>> rows_;  ///< per column: the row ranges it can touch
  std::vector<std::vector<int>> colours_;     ///< columns perturbed together in one evaluation
  std::vector<double> jac_;                   ///< band of dR/du, (kl + ku + 1) x na, column-major
  // The reduced system that is factored: the augmented unknowns but the joints' positions.
  int nr_ = 0, rkl_ = 0, rku_ = 0;
  double gh_ = 0.0;                               ///< of the last factor()
  std::vector<int> red_;                          ///< per augmented index: its reduced index, -1 if eliminated
  std::vector<int> aug_of_red_;                   ///< per reduced index: its augmented one
  std::vector<int> partner_;                      ///< per reduced index: the position its column takes in, or -1
  std::vector<std::pair<int, int>> eliminated_;   ///< state indices (position, velocity) of each joint component
  std::vector<int> kept_state_, kept_red_;        ///< the states that are factored, and their reduced indices
  // The eliminated columns' entries in the kept rows, for the right-hand side: the rows (reduced indices)
  // that each joint's position columns reach (joint m's are [moved_end_[m - 1], moved_end_[m])), and per row the three
  // columns' entries over gh (+-J, set by evaluate()) and times the factored gh (set by factor()).
  std::vector<int> moved_end_, moved_row_;
  std::vector<double> moved_value_, moved_scaled_;
  struct Fill {
    std::size_t dst, own, position;  ///< offset in the band storage; of J(i, column), of J(i, its position)
    bool has_position, constraint, diagonal;
  };
  std::vector<Fill> fill_;  ///< the factored matrix's entries, in column order
  BandLu lu_;
  Eigen::VectorXd u0_, r0_, br_;
  // What one evaluation of R works on: the augmented point u, its residual r and the pieces in between.
  struct Work {
    Work(const Model& m, int n, int nt) : s(m), u(n + nt), r(n + nt), x(n), T(nt), xdot(n), res(nt) {}
    Scratch s;
    Eigen::VectorXd u, r, x, T, xdot, res;
  };
  std::vector<Work> work_;  ///< one per member of the shared loop
  SharedLoop* loop_ = nullptr;
  /// Where J(i, j) is in jac_ (augmented indices, (i, j) within the band).
  std::size_t jac_offset(int i, int j) const { return static_cast<std::size_t>(j) * (kl_ + ku_ + 1) + ku_ + i - j; }
  double& jac(int i, int j) { return jac_[jac_offset(i, j)]; }
  void residual(double t, Work& w, Scratch& s) const;  ///< w.r = R(w.u), evaluated in s
  void colour_columns(double t, const std::vector<int>& colour, Work& w);
};

}  // namespace towsim
