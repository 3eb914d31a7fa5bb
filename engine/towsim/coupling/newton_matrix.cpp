#include "towsim/coupling/newton_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "towsim/coupling/derivative.hpp"
#include "towsim/coupling/end.hpp"
#include "towsim/physics/rigid_body.hpp"
#include "towsim/physics/tow_point.hpp"

namespace towsim {

namespace {

// A contiguous range [begin, end) of augmented unknowns, and the ranges its rows depend on.
struct Group {
  int begin = 0, end = 0;
  std::vector<int> deps;
};

// The heading that the yaw rotation follows: the top body's yaw, else the prescribed tow point's course.
double system_heading(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (m.layout.top.present()) return euler_zyx(body_pose(x, m.layout.top.pose).R).z();
  if (m.top.type == CableEnd::Type::prescribed) {
    const Eigen::Vector3d v = tow_point(m.tow, t).v;
    if (v.head<2>().norm() > 1e-9) return std::atan2(v.y(), v.x());
  }
  return 0.0;
}

}  // namespace

NewtonMatrix::NewtonMatrix(const Model& m) : m_(m) {
  const StateLayout& L = m.layout;
  const int N = L.links, nf = L.free_joints;
  n_ = L.size;
  nt_ = N;
  na_ = n_ + nt_;
  pos_state_.assign(n_, -1);
  pos_tension_.assign(nt_, -1);
  is_constraint_.assign(na_, 0);

  // Augmented order: top body, then per link k its tension and its lower joint k (if held in x), then
  // what is left of the state (the bottom body). Group ids: top, joint j, tension k, bottom.
  std::vector<Group> groups;
  int next = 0;
  auto add_states = [&](int from, int to) {
    Group g{next, next + (to - from), {}};
    for (int i = from; i < to; ++i) pos_state_[i] = next++;
    groups.push_back(g);
    return static_cast<int>(groups.size()) - 1;
  };
  // A body's block is split by what its rows depend on (body_eval.cpp), so that columns which reach only
  // the body's inner rows share evaluations with the cable columns beside the body:
  //   pose            <- pose, deflections, engine, tanks, fuel, the end joint and the end link's tension
  //   deflection k    <- rate k
  //   rate k          <- pose, control, guidance, deflection k, rate k  (the command, then the servo)
  //   control         <- pose, control, guidance      guidance <- pose, guidance
  //   engine          <- pose, engine                 tanks <- tanks        fuel <- pose, engine, fuel
  // and the end link's constraint sees the tow point's acceleration: the groups that the pose rows see. A
  // body state of no kind listed here is a layout this pattern does not know, and refused (a wrong pattern
  // would slow every Newton iteration unseen). 39 evaluations per Jacobian for the coupled default, where
  // the body as a pose and one more group took 52, and one group 55.
  const bool split = N > 0;
  struct Parts {
    int pose = -1, control = -1, engine = -1, tanks = -1, fuel = -1, guidance = -1;
    std::vector<int> deflection, rate;
  };
  auto add_body = [&](const BodySlots& B, Parts& P) {
    if (!B.present()) return -1;
    if (!split) return P.pose = add_states(B.begin, B.end);
    auto add = [&](int slot, int size, int& group) {
      if (slot >= 0 && size > 0) group = add_states(slot, slot + size);
    };
    // In state order, so that the block stays contiguous in the augmented order.
    for (int i = B.begin; i < B.end;) {
      if (i == B.pose) {
        add(B.pose, BodySlots::kPoseSize, P.pose);
        i += BodySlots::kPoseSize;
      } else if (i == B.actuators) {
        for (int k = 0; k < B.surfaces; ++k) {
          int d = -1, r = -1;
          add(B.actuator(k), 1, d);
          add(B.actuator(k) + 1, 1, r);
          P.deflection.push_back(d);
          P.rate.push_back(r);
        }
        i += 2 * B.surfaces;
      } else if (i == B.control && B.controls > 0) {
        add(B.control, B.controls, P.control);
        i += B.controls;
      } else if (i == B.engine) {
        add(B.engine, StateLayout::kEngineSize, P.engine);
        i += StateLayout::kEngineSize;
      } else if (i == B.tanks && B.tank_count > 0) {
        add(B.tanks, B.tank_count, P.tanks);
        i += B.tank_count;
      } else if (i == B.fuel) {
        add(B.fuel, 1, P.fuel);
        i += 1;
      } else if (i == B.guidance) {
        add(B.guidance, StateLayout::kGuidanceSize, P.guidance);
        i += StateLayout::kGuidanceSize;
      } else {
        throw std::logic_error("NewtonMatrix: body state " + std::to_string(i) + " is of no kind its pattern knows");
      }
    }
    return P.pose;
  };
  Parts top_parts, bottom_parts;
  const int top = add_body(L.top, top_parts);
  std::vector<int> joint(N + 1, -1), tension(N + 2, -1);
  for (int k = 1; k <= N; ++k) {
    groups.push_back(Group{next, next + 1, {}});
    is_constraint_[next] = 1;
    pos_tension_[k - 1] = next++;
    tension[k] = static_cast<int>(groups.size()) - 1;
    if (k <= nf) joint[k] = add_states(L.joint(k), L.joint(k) + 6);
  }
  const int bottom = add_body(L.bottom, bottom_parts);
  if (top >= 0) joint[0] = top;
  if (bottom >= 0 && N > 0) joint[N] = bottom;
  // Any state not yet placed (none with the present layouts) goes last, in its own group.
  for (int i = 0; i < n_; ++i)
    if (pos_state_[i] < 0) add_states(i, i + 1);

  auto dep_joints = [&](Group& g, int a, int b) {
    for (int j = std::max(a, 0); j <= std::min(b, N); ++j)
      if (joint[j] >= 0) g.deps.push_back(joint[j]);
  };
  auto dep_tensions = [&](Group& g, int a, int b) {
    for (int k = std::max(a, 1); k <= std::min(b, N); ++k) g.deps.push_back(tension[k]);
  };
  for (int j = 1; j <= nf; ++j) {
    dep_joints(groups[joint[j]], j - 1, j + 1);
    dep_tensions(groups[joint[j]], j, j + 1);
  }
  for (int k = 1; k <= N; ++k) {
    dep_joints(groups[tension[k]], k - 2, k + 1);
    dep_tensions(groups[tension[k]], k - 1, k + 1);
  }
  auto body_deps = [&](const Parts& P, int joint_next, int link) {
    if (!split) {
      groups[P.pose].deps.push_back(P.pose);
      dep_joints(groups[P.pose], joint_next, joint_next);
      dep_tensions(groups[P.pose], link, link);
      return;
    }
    auto dep = [&](int g, std::initializer_list<int> on) {
      if (g < 0) return;
      for (int d : on)
        if (d >= 0) groups[g].deps.push_back(d);
    };
    auto dep_all = [&](int g, const std::vector<int>& on) {
      if (g >= 0) groups[g].deps.insert(groups[g].deps.end(), on.begin(), on.end());
    };
    // What the tow point's acceleration, and so the pose rows, see.
    std::vector<int> dynamics = {P.pose, P.engine, P.tanks, P.fuel};
    dynamics.insert(dynamics.end(), P.deflection.begin(), P.deflection.end());
    dynamics.erase(std::remove(dynamics.begin(), dynamics.end(), -1), dynamics.end());
    dep_all(P.pose, dynamics);
    dep_joints(groups[P.pose], joint_next, joint_next);
    dep_tensions(groups[P.pose], link, link);
    dep_all(tension[link], dynamics);
    for (std::size_t k = 0; k < P.rate.size(); ++k) {
      dep(P.deflection[k], {P.rate[k]});
      dep(P.rate[k], {P.pose, P.control, P.guidance, P.deflection[k], P.rate[k]});
    }
    dep(P.control, {P.pose, P.control, P.guidance});
    dep(P.guidance, {P.pose, P.guidance});
    dep(P.engine, {P.pose, P.engine});
    dep(P.tanks, {P.tanks});
    dep(P.fuel, {P.pose, P.engine, P.fuel});
  };
  if (top >= 0) body_deps(top_parts, 1, 1);
  if (bottom >= 0) body_deps(bottom_parts, N - 1, N);
  // Every row sees its own unknown: the Newton matrix's diagonal is in the pattern even where J's is zero.
  for (Group& g : groups) {
    const int self = static_cast<int>(&g - groups.data());
    if (std::find(g.deps.begin(), g.deps.end(), self) == g.deps.end()) g.deps.push_back(self);
  }
  for (const Group& g : groups)
    for (int d : g.deps) {
      kl_ = std::max(kl_, (g.end - 1) - groups[d].begin);
      ku_ = std::max(ku_, (groups[d].end - 1) - g.begin);
    }
  kl_ = std::min(kl_, std::max(na_ - 1, 0));
  ku_ = std::min(ku_, std::max(na_ - 1, 0));

  // Rows touched by a column of group g: the groups whose rows depend on g. Columns whose rows do not
  // overlap share an evaluation (greedy colouring, in augmented order): about the size of the largest
  // body block, or 4 joints' worth of unknowns, whichever is more.
  std::vector<std::vector<int>> touched(groups.size());
  for (std::size_t r = 0; r < groups.size(); ++r)
    for (int d : groups[r].deps) touched[d].push_back(static_cast<int>(r));
  rows_.assign(na_, {});
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<std::pair<int, int>> ranges;
    for (int r : touched[g]) ranges.emplace_back(groups[r].begin, groups[r].end);
    std::sort(ranges.begin(), ranges.end());
    for (int j = groups[g].begin; j < groups[g].end; ++j) rows_[j] = ranges;
  }
  std::vector<std::vector<char>> used;
  for (int j = 0; j < na_; ++j) {
    std::size_t c = 0;
    for (; c < used.size(); ++c) {
      bool free = true;
      for (const auto& [a, b] : rows_[j])
        for (int i = a; i < b && free; ++i) free = !used[c][i];
      if (free) break;
    }
    if (c == used.size()) {
      used.emplace_back(na_, 0);
      colours_.emplace_back();
    }
    for (const auto& [a, b] : rows_[j])
      for (int i = a; i < b; ++i) used[c][i] = 1;
    colours_[c].push_back(j);
  }

  auto turn_body = [&](const BodySlots& B) {
    if (!B.present()) return;
    turned_.push_back({B.pose, B.pose + 1});
    turned_half_.push_back({B.pose + 3, B.pose + 6});  // (w, z) and (x, y) of q_z(angle) q
    turned_half_.push_back({B.pose + 4, B.pose + 5});
  };
  turn_body(L.top);
  for (int j = 1; j <= nf; ++j) {
    turned_.push_back({L.joint(j), L.joint(j) + 1});
    turned_.push_back({L.joint(j) + 3, L.joint(j) + 4});
  }
  turn_body(L.bottom);

  // The factored system leaves out the joints' positions (see the header): reduced index per augmented
  // one, each joint velocity paired with its position.
  std::vector<char> gone(na_, 0);
  for (int j = 1; j <= nf; ++j)
    for (int c = 0; c < 3; ++c) {
      eliminated_.push_back({L.joint(j) + c, L.joint(j) + 3 + c});
      gone[pos_state_[L.joint(j) + c]] = 1;
    }
  red_.assign(na_, -1);
  for (int a = 0; a < na_; ++a)
    if (!gone[a]) {
      red_[a] = static_cast<int>(aug_of_red_.size());
      aug_of_red_.push_back(a);
    }
  nr_ = static_cast<int>(aug_of_red_.size());
  for (int i = 0; i < n_; ++i)
    if (red_[pos_state_[i]] >= 0) {
      kept_state_.push_back(i);
      kept_red_.push_back(red_[pos_state_[i]]);
    }
  // The rows that a joint's three position columns reach (one list for the three: a group's columns
  // share their rows), as reduced indices.
  for (std::size_t k = 0; k < eliminated_.size(); k += 3) {
    for (const auto& [lo, hi] : rows_[pos_state_[eliminated_[k].first]])
      for (int i = lo; i < hi; ++i)
        if (red_[i] >= 0) moved_row_.push_back(red_[i]);
    moved_end_.push_back(static_cast<int>(moved_row_.size()));
  }
  moved_value_.assign(3 * moved_row_.size(), 0.0);
  moved_scaled_.assign(3 * moved_row_.size(), 0.0);
  partner_.assign(nr_, -1);
  for (const auto& [p, v] : eliminated_) partner_[red_[pos_state_[v]]] = pos_state_[p];
  for (int c = 0; c < nr_; ++c)
    for (const auto& [a, b] : rows_[aug_of_red_[c]])
      for (int i = a; i < b; ++i)
        if (red_[i] >= 0) {
          rkl_ = std::max(rkl_, red_[i] - c);
          rku_ = std::max(rku_, c - red_[i]);
        }

  jac_.assign(static_cast<std::size_t>(kl_ + ku_ + 1) * na_, 0.0);
  lu_.resize(nr_, rkl_, rku_);
  // The factored matrix's entries as a list, in the order factor() used to visit them: where each goes, and
  // the Jacobian entries it is made of (its own column's and, for a velocity, its position's). Below these
  // rows every column of the factored matrix is zero, and right of these columns every row, whatever the
  // Jacobian's values: the band LU's pattern.
  std::vector<int> lowest(nr_), last(nr_);
  for (int r = 0; r < nr_; ++r) lowest[r] = last[r] = r;
  for (int c = 0; c < nr_; ++c) {
    const int a = aug_of_red_[c], p = partner_[c];
    for (const auto& [lo, hi] : rows_[a])
      for (int i = lo; i < hi; ++i) {
        const int r = red_[i];
        if (r < 0) continue;
        fill_.push_back({lu_.offset(r, c), jac_offset(i, a), p >= 0 ? jac_offset(i, p) : 0, p >= 0,
                         is_constraint_[i] != 0, i == a});
        lowest[c] = std::max(lowest[c], r);
        last[r] = std::max(last[r], c);
      }
  }
  lu_.set_lowest_rows(std::move(lowest));
  lu_.set_last_columns(std::move(last));
  u0_.resize(na_);
  r0_.resize(na_);
  br_.resize(nr_);
  work_.emplace_back(m, n_, nt_);
}

void NewtonMatrix::share(SharedLoop* loop) {
  loop_ = loop;
  const int members = loop ? loop->members() : 1;
  if (static_cast<int>(work_.size()) == members) return;
  // New work areas, built in place: a Work is never moved (its Scratch holds Eigen factorizations whose
  // state is unset until first used, and moving one reads it). They hold nothing between evaluations.
  std::vector<Work> w;
  w.reserve(static_cast<std::size_t>(members));
  for (int i = 0; i < members; ++i) w.emplace_back(m_, n_, nt_);
  work_.swap(w);
}

void NewtonMatrix::residual(double t, Work& w, Scratch& s) const {
  for (int i = 0; i < n_; ++i) w.x[i] = w.u[pos_state_[i]];
  for (int k = 0; k < nt_; ++k) w.T[k] = w.u[pos_tension_[k]];
  constrained_derivative(m_, t, w.x, w.T, s, w.xdot, w.res);
  for (int i = 0; i < n_; ++i) w.r[pos_state_[i]] = w.xdot[i];
  for (int k = 0; k < nt_; ++k) w.r[pos_tension_[k]] = w.res[k];
}

void NewtonMatrix::colour_columns(double t, const std::vector<int>& colour, Work& w) {
  const double sq = std::sqrt(std::numeric_limits<double>::epsilon());
  w.u = u0_;
  for (int j : colour) w.u[j] += sq * std::max(std::abs(u0_[j]), 1.0);
  residual(t, w, w.s);
  for (int j : colour) {
    const double inv = 1.0 / (w.u[j] - u0_[j]);
    for (const auto& [a, b] : rows_[j])
      for (int i = a; i < b; ++i) jac(i, j) = (w.r[i] - r0_[i]) * inv;
  }
}

int NewtonMatrix::evaluate(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Scratch& s) {
  heading_ = system_heading(m_, t, x);
  delta_ = 0.0;
  cos_ = cos_half_ = 1.0;
  sin_ = sin_half_ = 0.0;
  Work& w0 = work_[0];
  calc_derivative(m_, t, x, s, w0.xdot);
  for (int i = 0; i < n_; ++i) u0_[pos_state_[i]] = x[i];
  for (int k = 0; k < nt_; ++k) u0_[pos_tension_[k]] = s.tension[k];
  w0.u = u0_;
  residual(t, w0, s);
  r0_ = w0.r;
  const int nc = static_cast<int>(colours_.size());
  if (!loop_ || loop_->members() == 1)
    for (int c = 0; c < nc; ++c) colour_columns(t, colours_[c], w0);
  else
    loop_->run(nc, [&](int c, int member) { colour_columns(t, colours_[c], work_[member]); });
  // The eliminated columns' entries in the kept rows, joint by joint, three to a row (x, y, z): the Newton
  // matrix's entry (i, p) is gh * (+-J(i, p)) off the diagonal (+ in a constraint row), so the signed
  // J(i, p) is kept once per Jacobian and the solve multiplies it by gh.
  for (std::size_t k = 0, e = 0; k < eliminated_.size(); k += 3)
    for (const int stop = moved_end_[k / 3]; static_cast<int>(e) < stop; ++e) {
      const int i = aug_of_red_[moved_row_[e]];
      for (int c = 0; c < 3; ++c) {
        const double j = jac_[jac_offset(i, pos_state_[eliminated_[k + c].first])];
        moved_value_[3 * e + c] = is_constraint_[i] ? j : -j;
      }
    }
  return 2 + nc;
}

bool NewtonMatrix::factor(double gh) {
  gh_ = gh;
  lu_.clear();
  // Each entry is the Newton matrix's (i, a), I - gh J in a state row and gh J in a constraint row, plus gh
  // times its (i, p), p the position that a velocity's column takes in.
  double* lu = lu_.data();
  for (const Fill& f : fill_) {
    const double g = gh * jac_[f.own];
    const double own = f.constraint ? g : (f.diagonal ? 1.0 : 0.0) - g;
    double moved = 0.0;
    if (f.has_position) {
      const double gp = gh * jac_[f.position];
      moved = gh * (f.constraint ? gp : 0.0 - gp);
    }
    lu[f.dst] = own + moved;
  }
  moved_scaled_.resize(moved_value_.size());
  for (std::size_t e = 0; e < moved_value_.size(); ++e) moved_scaled_[e] = gh * moved_value_[e];
  return lu_.factor();
}

void NewtonMatrix::turn_to(double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
  delta_ = std::remainder(system_heading(m_, t, x) - heading_, 6.28318530717958647692);
  cos_ = std::cos(delta_);
  sin_ = std::sin(delta_);
  cos_half_ = std::cos(0.5 * delta_);
  sin_half_ = std::sin(0.5 * delta_);
}

void NewtonMatrix::rotate(Eigen::Ref<Eigen::VectorXd> v, double sign) const {
  auto turn = [&v](const std::vector<Pair>& pairs, double cc, double ss) {
    for (const Pair& p : pairs) {
      const double a = v[p.i], b = v[p.j];
      v[p.i] = cc * a - ss * b;
      v[p.j] = ss * a + cc * b;
    }
  };
  turn(turned_, cos_, sign * sin_);
  turn(turned_half_, cos_half_, sign * sin_half_);
}

void NewtonMatrix::solve(Eigen::Ref<Eigen::VectorXd> rhs) {
  if (delta_ != 0.0) rotate(rhs, -1.0);
  br_.setZero();  // the constraint rows' right-hand side is zero
  const int nk = static_cast<int>(kept_state_.size());
  for (int q = 0; q < nk; ++q) br_[kept_red_[q]] = rhs[kept_state_[q]];
  // dr = b_r + gh dv: the position columns move to the right-hand side with b_r, a joint's three at a time.
  std::size_t e = 0;
  for (std::size_t k = 0; k < eliminated_.size(); k += 3) {
    const double b0 = rhs[eliminated_[k].first], b1 = rhs[eliminated_[k + 1].first], b2 = rhs[eliminated_[k + 2].first];
    for (const std::size_t stop = static_cast<std::size_t>(moved_end_[k / 3]); e < stop; ++e) {
      const double* v = &moved_scaled_[3 * e];
      br_[moved_row_[e]] -= v[0] * b0 + v[1] * b1 + v[2] * b2;
    }
  }
  lu_.solve(br_);
  for (int q = 0; q < nk; ++q) rhs[kept_state_[q]] = br_[kept_red_[q]];
  for (const auto& [p, v] : eliminated_) rhs[p] += gh_ * rhs[v];
  if (delta_ != 0.0) rotate(rhs, 1.0);
}

}  // namespace towsim
