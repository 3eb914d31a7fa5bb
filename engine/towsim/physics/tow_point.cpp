#include "towsim/physics/tow_point.hpp"

#include <algorithm>
#include <cmath>

namespace towsim {

namespace {
Eigen::Vector3d course(double psi) { return {std::cos(psi), std::sin(psi), 0.0}; }
Eigen::Vector3d starboard(double psi) { return {-std::sin(psi), std::cos(psi), 0.0}; }

TowPointState table_point(const TowPointMotion& m, double t) {
  const auto& T = m.table_t;
  const std::size_t n = T.size();
  std::size_t i = std::upper_bound(T.begin(), T.end(), t) - T.begin();
  i = std::clamp<std::size_t>(i, 1, n - 1) - 1;
  const double h = T[i + 1] - T[i], s = std::clamp((t - T[i]) / h, 0.0, 1.0);
  const Eigen::Vector3d &p0 = m.table_p[i], &p1 = m.table_p[i + 1];
  const Eigen::Vector3d m0 = m.table_v[i] * h, m1 = m.table_v[i + 1] * h;
  // Cubic Hermite basis and its derivatives in s.
  const double s2 = s * s, s3 = s2 * s;
  TowPointState st;
  st.p = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  st.v = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h;
  st.a = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h);
  return st;
}
}  // namespace

TowPointState tow_point(const TowPointMotion& m, double t) {
  if (m.kind == TowPointMotion::Kind::table) return table_point(m, t);
  const double U = m.speed;
  if (m.kind == TowPointMotion::Kind::straight || t <= m.turn_start)
    return {m.start_n + U * t * course(m.heading), U * course(m.heading), Eigen::Vector3d::Zero()};

  // Turn: centre on the inside of the straight leg's end point.
  const double R = m.turn_radius, sg = m.turn_sign;
  const Eigen::Vector3d p_s = m.start_n + U * m.turn_start * course(m.heading);
  const Eigen::Vector3d centre = p_s + sg * R * starboard(m.heading);
  const double t_turn_end = m.turn_angle > 0.0 ? m.turn_start + m.turn_angle * R / U : INFINITY;
  const double tt = std::min(t, t_turn_end);
  const double psi = m.heading + sg * U * (tt - m.turn_start) / R;
  TowPointState st{centre - sg * R * starboard(psi), U * course(psi), sg * U * U / R * starboard(psi)};
  if (t > t_turn_end) {
    st.p += U * (t - t_turn_end) * course(psi);
    st.a.setZero();
  }
  return st;
}

std::vector<Eigen::Vector3d> natural_spline_slopes(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p) {
  const std::size_t n = t.size();
  std::vector<Eigen::Vector3d> slope(n, Eigen::Vector3d::Zero());
  if (n < 2) return slope;
  if (n == 2) {
    slope[0] = slope[1] = (p[1] - p[0]) / (t[1] - t[0]);
    return slope;
  }
  // Second derivatives M_i of the natural spline (M_0 = M_{n-1} = 0) by the Thomas algorithm.
  std::vector<double> c(n, 0.0);
  std::vector<Eigen::Vector3d> d(n, Eigen::Vector3d::Zero()), M(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const Eigen::Vector3d rhs = 6.0 * ((p[i + 1] - p[i]) / h1 - (p[i] - p[i - 1]) / h0);
    const double diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
    c[i] = h1 / diag;
    d[i] = (rhs - h0 * d[i - 1]) / diag;
  }
  for (std::size_t i = n - 2; i >= 1; --i) M[i] = d[i] - c[i] * M[i + 1];
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double h = t[i + 1] - t[i];
    slope[i] = (p[i + 1] - p[i]) / h - h * (2.0 * M[i] + M[i + 1]) / 6.0;
  }
  const double h = t[n - 1] - t[n - 2];
  slope[n - 1] = (p[n - 1] - p[n - 2]) / h + h * (M[n - 2] + 2.0 * M[n - 1]) / 6.0;
  return slope;
}

}  // namespace towsim
