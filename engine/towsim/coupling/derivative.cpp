#include "towsim/coupling/derivative.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "towsim/coupling/end.hpp"
#include "towsim/physics/cable_loads.hpp"
#include "towsim/physics/tow_point.hpp"
#include "towsim/physics/mass_properties.hpp"

namespace towsim {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Fills the ends' kinematics and r, v of every joint: joint 0 from the top end, joints in x, joint N from
// the bottom end.
void joint_kinematics(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x, Scratch& s) {
  const int N = m.layout.links;
  end_kinematics(m.top, m.layout.top, x, s.top);
  if (m.top.type == CableEnd::Type::prescribed) {
    const TowPointState tp = tow_point(m.tow, t);
    s.top.r = tp.p;
    s.top.v = tp.v;
    s.top.b = tp.a;
  }
  end_kinematics(m.bottom, m.layout.bottom, x, s.bottom);
  if (N == 0) return;
  s.r[0] = s.top.r;
  s.v[0] = s.top.v;
  for (int j = 1; j <= m.layout.free_joints; ++j) {
    s.r[j] = x.segment<3>(m.layout.joint(j));
    s.v[j] = x.segment<3>(m.layout.joint(j) + 3);
  }
  if (m.bottom.is_point()) {
    s.bottom.r = s.r[N];
    s.bottom.v = s.v[N];
  } else {
    s.r[N] = s.bottom.r;
    s.v[N] = s.bottom.v;
  }
}

void body_eval(const Model& m, const CableEnd& end, const BodySlots& slots, double t,
               const Eigen::Ref<const Eigen::VectorXd>& x, EndState& es, BodyOutputs& out,
               Eigen::Ref<Eigen::VectorXd> xdot) {
  if (!slots.present()) return;  // a docked towfish has no block of its own
  if (end.type == CableEnd::Type::towfish) towfish_eval(m, end.towfish, slots, x, es, out, xdot);
  if (end.type == CableEnd::Type::vehicle) vehicle_eval(m, end.vehicle, slots, t, x, es, out, xdot);
}

// Half of each adjacent link's mass and normal added mass, lumped at joint j:
// M_j = m_j I + sum_k a_k (I - e_k e_k^T), written out by coefficient (this is the hot loop).
Matrix3d lumped_mass(const Model& m, const Scratch& s, int j) {
  const int N = m.layout.links;
  const Cable& c = m.cable;
  const double ma = m.env.fluid_loads ? c.added_mass_per_length : 0.0;
  Matrix3d M;
  M.setZero();
  double diag = 0.0;
  for (int k = j; k <= j + 1; ++k) {
    if (k < 1 || k > N) continue;
    const double L = 0.5 * c.link_length[k - 1];
    const double a = ma * L;
    diag += (c.mass_per_length + ma) * L;
    const Vector3d& e = s.e[k - 1];
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) M(r, q) -= a * e[r] * e[q];
  }
  for (int r = 0; r < 3; ++r) M(r, r) += diag;
  return M;
}

}  // namespace

Eigen::Vector3d joint_position(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x, int j) {
  if (j >= 1 && j <= m.layout.free_joints) return x.segment<3>(m.layout.joint(j));
  const CableEnd& end = j == 0 ? m.top : m.bottom;
  switch (end.type) {
    case CableEnd::Type::prescribed:
      return tow_point(m.tow, t).p;
    case CableEnd::Type::anchor:
      return end.anchor_n;
    default: {
      const BodyPose p = body_pose(x, (j == 0 ? m.layout.top : m.layout.bottom).pose);
      return p.r_o + p.R * end_tow_point(end);
    }
  }
}

double link_drift(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
  // |l - L| / L from |l^2 / L^2 - 1| / (1 + l / L) without a square root for the joints held in x (run
  // once per step); the exact form for the few links that end on a prescribed point or the body.
  const int N = m.layout.links;
  double worst = 0.0;
  if (N == 0) return worst;
  auto exact = [&](const Vector3d& a, const Vector3d& b, int k) {
    const double L = m.cable.link_length[k - 1];
    worst = std::max(worst, std::abs((b - a).norm() - L) / L);
  };
  const Vector3d r0 = joint_position(m, t, x, 0);
  const int nf = m.layout.free_joints;
  if (nf == 0) {
    exact(r0, joint_position(m, t, x, N), 1);
    return worst;
  }
  exact(r0, x.segment<3>(m.layout.joint(1)), 1);
  for (int k = 2; k <= nf; ++k) {
    const double q = (x.segment<3>(m.layout.joint(k)) - x.segment<3>(m.layout.joint(k - 1))).squaredNorm() *
                     m.cable.inv_length_sq[k - 1];
    worst = std::max(worst, std::abs(q - 1.0) / (1.0 + q));  // (1 + l/L) ~ 2 for q ~ 1: |l - L|/L
  }
  if (nf < N) exact(x.segment<3>(m.layout.joint(nf)), joint_position(m, t, x, N), N);
  return worst;
}

void project_state(const Model& m, double t, Eigen::Ref<Eigen::VectorXd> x) {
  for (const BodySlots* b : {&m.layout.top, &m.layout.bottom})
    if (b->present()) {
      auto q = x.segment<4>(b->pose + 3);
      q /= q.norm();
    }
  if (m.layout.links == 0) return;
  // Scale each link to length L with one Newton step of 1/sqrt about 1 (x = |d|^2/L^2, 1/sqrt(x) ~ (3 - x)/2):
  // the residual is 3/8 (x - 1)^2, below 1e-9 for the drift of one step, and the next step removes it.
  // (A sequential sqrt and division per joint made this the costliest part of a step.)
  EndState top;
  end_kinematics(m.top, m.layout.top, x, top);
  if (m.top.type == CableEnd::Type::prescribed) {
    const TowPointState tp = tow_point(m.tow, t);
    top.r = tp.p;
    top.v = tp.v;
  }
  Vector3d r_prev = top.r, v_prev = top.v;
  const double* L = m.cable.link_length.data();
  const double* inv_L2 = m.cable.inv_length_sq.data();
  for (int j = 1; j <= m.layout.free_joints; ++j) {
    double* r = x.data() + m.layout.joint(j);
    double* v = r + 3;
    Vector3d d(r[0] - r_prev.x(), r[1] - r_prev.y(), r[2] - r_prev.z());
    const double scale = 0.5 * (3.0 - d.squaredNorm() * inv_L2[j - 1]);
    d *= scale;
    const Vector3d dv(v[0] - v_prev.x(), v[1] - v_prev.y(), v[2] - v_prev.z());
    const double along = d.dot(dv) / (L[j - 1] * L[j - 1]);
    for (int i = 0; i < 3; ++i) {
      r[i] = r_prev[i] + d[i];
      v[i] -= along * d[i];
    }
    r_prev = Vector3d(r[0], r[1], r[2]);
    v_prev = Vector3d(v[0], v[1], v[2]);
  }
  // A body at the bottom end: the last link is put right by translating the body (its origin moves by the
  // link's length error, its velocity loses the relative velocity along the link), so that no link is
  // left to the Baumgarte terms alone (steps of seconds would let it drift).
  const int N = m.layout.links;
  if (!m.layout.bottom.present() || m.layout.free_joints != N - 1) return;
  const int o = m.layout.bottom.pose;
  const BodyPose p = body_pose(x, o);
  const Vector3d tow_b = end_tow_point(m.bottom);
  Vector3d d = p.r_o + p.R * tow_b - r_prev;
  const double scale = 0.5 * (3.0 - d.squaredNorm() * m.cable.inv_length_sq[N - 1]);
  x.segment<3>(o) += (scale - 1.0) * d;
  d *= scale;
  const Vector3d v_end = p.R * (p.nu.head<3>() + p.nu.tail<3>().cross(tow_b));
  const double along = d.dot(v_end - v_prev) * m.cable.inv_length_sq[N - 1];
  x.segment<3>(o + 7) -= p.R.transpose() * (along * d);
}

namespace {

// A body's servo rates at least their rate limits.
void at_least_rate_limits(const BodySlots& b, const std::vector<LiftingSurface>& surfaces,
                          Eigen::Ref<Eigen::VectorXd> mag) {
  for (int k = 0; k < b.surfaces; ++k) {
    const int o = b.actuator(k) + 1;
    mag[o] = std::max(mag[o], surfaces[k].actuator.rate_limit);
  }
}

}  // namespace

void state_magnitudes(const Model& m, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> mag) {
  mag = x.cwiseAbs();
  if (m.top.type == CableEnd::Type::vehicle) at_least_rate_limits(m.layout.top, m.top.vehicle.surfaces, mag);
}

void newton_magnitudes(const Model& m, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> mag) {
  state_magnitudes(m, x, mag);
  const StateLayout& L = m.layout;
  auto vector_length = [&](int o) {
    const double v = x.segment<3>(o).norm();
    for (int k = 0; k < 3; ++k) mag[o + k] = std::max(mag[o + k], v);
  };
  for (int j = 1; j <= L.free_joints; ++j) {
    vector_length(L.joint(j));
    vector_length(L.joint(j) + 3);
  }
  for (const BodySlots* b : {&L.top, &L.bottom})
    if (b->present()) {
      vector_length(b->pose + 7);
      vector_length(b->pose + 10);
    }
  if (m.bottom.type == CableEnd::Type::towfish && L.bottom.present())
    at_least_rate_limits(L.bottom, m.bottom.towfish.surfaces, mag);
}

double mechanical_energy(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
  Scratch s(m);
  joint_kinematics(m, t, x, s);
  const int N = m.layout.links;
  const Cable& c = m.cable;
  double E = 0.0;
  for (int j = 0; j <= N && N > 0; ++j) {
    double mass = 0.0, weight = 0.0;
    for (int k : {j, j + 1})
      if (k >= 1 && k <= N) {
        mass += 0.5 * c.mass_per_length * c.link_length[k - 1];
        weight += 0.5 * c.wet_weight_per_length * c.link_length[k - 1];
      }
    if (j == N && m.bottom.type == CableEnd::Type::sphere) {
      mass += m.bottom.sphere.mass;
      weight += m.bottom.sphere.wet_weight;
    }
    E += 0.5 * mass * s.v[j].squaredNorm() - weight * s.r[j].z();
  }
  const double rho_g = m.env.rho * m.env.g;
  if (m.bottom.type == CableEnd::Type::towfish && m.layout.bottom.present()) {  // (a docked one is not counted)
    const Towfish& f = m.bottom.towfish;
    const BodyPose& p = s.bottom.pose;
    E += 0.5 * p.nu.dot(f.mass_rb * p.nu);
    E -= f.mass * m.env.g * (p.r_o + p.R * f.cg_b).z();
    E += rho_g * f.displaced_volume * p.r_o.z();
  }
  if (m.top.type == CableEnd::Type::vehicle) {
    const Vehicle& v = m.top.vehicle;
    const BodySlots& L = m.layout.top;
    const MassProperties mp = vehicle_mass_properties(v, m.env.rho, x.data() + L.tanks, x[L.fuel]);
    const BodyPose& p = s.top.pose;
    E += 0.5 * p.nu.dot(mp.M_rb * p.nu);
    E -= mp.mass * m.env.g * (p.r_o + p.R * mp.cg_b).z();
    E += rho_g * v.hull_volume * p.r_o.z();  // the mast's buoyancy is not counted (energy tests run without it)
  }
  return E;
}

void prepare_drag_solve(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x, double gh,
                        Scratch& s) {
  const int N = m.layout.links;
  if (N == 0) return;
  joint_kinematics(m, t, x, s);
  for (int k = 1; k <= N; ++k) {
    const Vector3d d = s.r[k] - s.r[k - 1];
    s.e[k - 1] = d / d.norm();
  }
  Matrix3d D_prev = link_drag_damping(m.cable, m.env, s.e[0], 0.5 * (s.v[1] + s.v[0]), m.cable.link_length[0]);
  for (int j = 1; j <= m.layout.free_joints; ++j) {
    Matrix3d M = lumped_mass(m, s, j);
    Matrix3d D = 0.5 * D_prev;
    if (j < N) {
      const Matrix3d D_next = link_drag_damping(m.cable, m.env, s.e[j], 0.5 * (s.v[j + 1] + s.v[j]), m.cable.link_length[j]);
      D += 0.5 * D_next;
      D_prev = D_next;
    } else if (m.bottom.type == CableEnd::Type::sphere) {
      const SphereBody& b = m.bottom.sphere;
      M += (b.mass + (m.env.fluid_loads ? b.added_mass : 0.0)) * Matrix3d::Identity();
      if (m.env.fluid_loads) {
        const Vector3d u = s.v[N] - m.env.current_n;
        const double un = u.norm(), k = 0.5 * m.env.rho * b.drag_coeff * b.area;
        D += k * un * Matrix3d::Identity();
        if (un > 1e-12) D += k * u * u.transpose() / un;
      }
    }
    s.G[j] = (M + gh * D).inverse() * M;  // (I + gh M^-1 D)^-1
  }
}

void apply_drag_solve(const Model& m, const Scratch& s, double gh, Eigen::Ref<Eigen::VectorXd> rhs) {
  for (int j = 1; j <= m.layout.free_joints; ++j) {
    const int o = m.layout.joint(j);
    const Vector3d dv = s.G[j] * rhs.segment<3>(o + 3);
    rhs.segment<3>(o + 3) = dv;
    rhs.segment<3>(o) += gh * dv;
  }
}

namespace {

// Steps 1-4 and the assembly of step 5 (below): everything before the tension solve. Returns false when
// there is no cable (the top body alone, or carrying the docked towfish), whose derivative is then complete.
bool tension_system(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x, Scratch& s,
                    Eigen::Ref<Eigen::VectorXd> xdot) {
  const StateLayout& L = m.layout;
  const int N = L.links;
  const Cable& c = m.cable;
  xdot.setZero();

  // 1. Kinematics of both ends and every joint.
  joint_kinematics(m, t, x, s);

  // 2. Each body end: controller, actuators, propulsion, tanks, fuel, guidance; mass matrix and loads.
  body_eval(m, m.top, L.top, t, x, s.top, s.top_out, xdot);
  body_eval(m, m.bottom, L.bottom, t, x, s.bottom, s.bottom_out, xdot);
  if (N == 0) {
    // No cable: the top body alone, or carrying the docked towfish.
    if (L.top.present()) {
      if (m.docked) add_docked_towfish(m, s.top, s.bottom_out);
      end_mobility(m.top, m.env, Matrix3d::Zero(), Vector3d::Zero(), s.top);
      s.top.nudot = s.top.nudot_free;
      write_pose_derivative(x, L.top.pose, s.top, xdot);
    }
    s.tow_force_n.setZero();
    s.end_force_n.setZero();
    return false;
  }

  // 3. Link geometry and distributed loads (wet weight, drag, side force), mid-point velocity.
  for (int k = 1; k <= N; ++k) {
    const Vector3d d = s.r[k] - s.r[k - 1];
    s.len[k - 1] = d.norm();
    s.e[k - 1] = d * (1.0 / s.len[k - 1]);
    s.f[k - 1] = link_load(c, m.env, s.e[k - 1], 0.5 * (s.v[k] + s.v[k - 1]), c.link_length[k - 1]);
  }

  // 4. Joint mobilities and tension-free accelerations b_j. An interior joint's mass matrix is
  //    M = c I - a e e^T - b f f^T (e, f its two links, a, b their half normal added masses), whose
  //    inverse applied to v is (v + a z1 e + b z2 f) / c with K z = (e.v, f.v), K = [c-a, -g b; -g a, c-b],
  //    g = e.f (Woodbury). Only the products W e_j, W e_{j+1} and W F_j are needed. The two end joints
  //    get their mobility from the end (coupling/end.hpp): the same function at joint 0 and joint N.
  const double ma = m.env.fluid_loads ? c.added_mass_per_length : 0.0;
  for (int j = 0; j <= N; ++j) {
    s.F[j] = Vector3d::Zero();
    if (j >= 1) s.F[j] += 0.5 * s.f[j - 1];
    if (j < N) s.F[j] += 0.5 * s.f[j];
  }
  s.M[0] = lumped_mass(m, s, 0);
  s.M[N] = lumped_mass(m, s, N);
  for (int j = 1; j < N; ++j) {
    const double La = 0.5 * c.link_length[j - 1], Lb = 0.5 * c.link_length[j];
    const double a = ma * La, bb = ma * Lb, cc = (c.mass_per_length + ma) * (La + Lb);
    const Vector3d &e = s.e[j - 1], &f = s.e[j];
    const double g = e.dot(f);
    const double k11 = cc - a, k12 = -g * bb, k21 = -g * a, k22 = cc - bb, det = k11 * k22 - k12 * k21;
    const double inv_cdet = 1.0 / (cc * det), inv_det = cc * inv_cdet, inv_c = det * inv_cdet;  // one division
    auto mobility = [&](const Vector3d& v) {
      const double p1 = e.dot(v), p2 = f.dot(v);
      const double z1 = (k22 * p1 - k12 * p2) * inv_det, z2 = (k11 * p2 - k21 * p1) * inv_det;
      return Vector3d((v + a * z1 * e + bb * z2 * f) * inv_c);
    };
    s.b[j] = mobility(s.F[j]);
    s.W_e_self[j] = mobility(e);
    s.W_e_next[j] = mobility(f);
  }
  end_mobility(m.top, m.env, s.M[0], s.F[0], s.top);
  end_mobility(m.bottom, m.env, s.M[N], s.F[N], s.bottom);
  s.W[0] = s.top.W;
  s.b[0] = s.top.b;
  s.W[N] = s.bottom.W;
  s.b[N] = s.bottom.b;

  // 5. Tridiagonal tension system, one row per link (solved by the caller).
  s.W_e_next[0] = s.W[0] * s.e[0];
  s.W_e_self[N] = s.W[N] * s.e[N - 1];
  const double beta = m.sim.constraint_rate;
  for (int k = 1; k <= N; ++k) {
    const Vector3d& e = s.e[k - 1];
    const Vector3d dv = s.v[k] - s.v[k - 1];
    const double edv = e.dot(dv), l = s.len[k - 1];
    s.diag[k - 1] = -(e.dot(s.W_e_self[k]) + e.dot(s.W_e_next[k - 1]));
    s.lower[k - 1] = k >= 2 ? e.dot(s.W_e_self[k - 1]) : 0.0;
    s.upper[k - 1] = k < N ? e.dot(s.W_e_next[k]) : 0.0;
    s.rhs[k - 1] = -(dv.squaredNorm() - edv * edv) / l - 2.0 * beta * edv -
                   beta * beta * (l - c.link_length[k - 1]) - e.dot(s.b[k] - s.b[k - 1]);
  }
  return true;
}

// Steps 6-7 with the tensions in s.tension.
void finish_derivative(const Model& m, const Eigen::Ref<const Eigen::VectorXd>& x, Scratch& s,
                       Eigen::Ref<Eigen::VectorXd> xdot) {
  const StateLayout& L = m.layout;
  const int N = L.links;

  // 6. Joint accelerations and the cable's forces on the two ends (equal and opposite to the forces that
  //    the ends' tow points exert on the cable).
  auto accel = [&](int j) {
    Vector3d a = s.b[j];
    if (j >= 1) a -= s.tension[j - 1] * s.W_e_self[j];
    if (j < N) a += s.tension[j] * s.W_e_next[j];
    return a;
  };
  for (int j = 1; j <= L.free_joints; ++j) {
    const int o = L.joint(j);
    xdot.segment<3>(o) = s.v[j];
    xdot.segment<3>(o + 3) = accel(j);
  }
  s.tow_accel_n = accel(0);
  s.tow_force_n = s.tension[0] * s.e[0] + 0.5 * s.f[0] - s.M[0] * s.tow_accel_n;
  const Vector3d a_end = accel(N);
  s.end_force_n = 0.5 * s.f[N - 1] - s.M[N] * a_end - s.tension[N - 1] * s.e[N - 1];

  // 7. Body ends: accelerations under the cable force at their tow points, and pose derivatives.
  if (L.top.present()) {
    s.top.nudot = body_acceleration(s.top, s.tension[0] * s.e[0]);
    write_pose_derivative(x, L.top.pose, s.top, xdot);
  }
  if (L.bottom.present()) {
    s.bottom.nudot = body_acceleration(s.bottom, -s.tension[N - 1] * s.e[N - 1]);
    write_pose_derivative(x, L.bottom.pose, s.bottom, xdot);
  }
}

}  // namespace

void calc_derivative(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x, Scratch& s,
                     Eigen::Ref<Eigen::VectorXd> xdot) {
  if (!tension_system(m, t, x, s, xdot)) return;
  // 5. The tridiagonal tension system's solution (Thomas algorithm).
  const int N = m.layout.links;
  for (int k = 0; k < N; ++k) {
    const double inv = 1.0 / (s.diag[k] - (k > 0 ? s.lower[k] * s.cprime[k - 1] : 0.0));
    s.cprime[k] = s.upper[k] * inv;
    s.tension[k] = (s.rhs[k] - (k > 0 ? s.lower[k] * s.tension[k - 1] : 0.0)) * inv;
  }
  for (int k = N - 2; k >= 0; --k) s.tension[k] -= s.cprime[k] * s.tension[k + 1];
  finish_derivative(m, x, s, xdot);
}

void constrained_derivative(const Model& m, double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& tension, Scratch& s,
                            Eigen::Ref<Eigen::VectorXd> xdot, Eigen::Ref<Eigen::VectorXd> residual) {
  if (!tension_system(m, t, x, s, xdot)) return;
  const int N = m.layout.links;
  for (int k = 0; k < N; ++k) {
    s.tension[k] = tension[k];
    residual[k] = s.diag[k] * tension[k] - s.rhs[k];
    if (k > 0) residual[k] += s.lower[k] * tension[k - 1];
    if (k + 1 < N) residual[k] += s.upper[k] * tension[k + 1];
  }
  finish_derivative(m, x, s, xdot);
}

}  // namespace towsim
