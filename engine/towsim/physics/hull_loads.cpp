#include "towsim/physics/hull_loads.hpp"

#include <algorithm>
#include <cmath>

namespace towsim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

Vec6 hull_loads(const Hull& h, double rho, const Vec6& nu_r) {
  Vec6 tau = Vec6::Zero();
  const double u = nu_r[0], v = nu_r[1], w = nu_r[2], p = nu_r[3], q = nu_r[4], r = nu_r[5];
  const double half_rho = 0.5 * rho, a_front = h.frontal_area();
  tau[0] -= half_rho * h.axial_drag_coeff * a_front * u * std::abs(u);
  // The strips' sums in locals (in the same order), not in tau: stores to tau, which the compiler must
  // assume may alias the strip arrays, made this loop 5 % of a coupled run.
  double Ys = 0.0, Zs = 0.0, Ms = 0.0, Ns = 0.0;
  const double* sx = h.strip_x.data();
  const double* sr = h.strip_radius.data();
  const double* sdx = h.strip_dx.data();
  const double cd = h.crossflow_drag_coeff;
  for (std::size_t i = 0, n = h.strip_x.size(); i < n; ++i) {
    const double x = sx[i];
    const double vl = v + x * r, wl = w - x * q;
    const double k = half_rho * cd * 2.0 * sr[i] * sdx[i] * std::sqrt(vl * vl + wl * wl);  // (not hypot: no overflow at these magnitudes)
    Ys -= k * vl;
    Zs -= k * wl;
    Ms += x * k * wl;
    Ns -= x * k * vl;
  }
  tau[1] = Ys;
  tau[2] = Zs;
  tau[4] = Ms;
  tau[5] = Ns;
  const double x = h.body_lift_x;
  const double k = half_rho * h.body_lift_coeff * a_front * std::abs(u);
  const double Y = -k * (v + x * r), Z = -k * (w - x * q);
  tau[1] += Y;
  tau[2] += Z;
  tau[4] -= x * Z;
  tau[5] += x * Y;
  tau[3] -= h.roll_damping * p * std::abs(p);
  return tau;
}

void make_hull_strips(Hull& h, double nose, double tail, double tail_d, int strips) {
  const double L = h.length, R = 0.5 * h.diameter, x_nose = h.nose_x, x_tail = h.nose_x - L;
  h.strip_x.clear();
  h.strip_dx.clear();
  h.strip_radius.clear();
  for (int i = 0; i < strips; ++i) {
    const double x = x_tail + (i + 0.5) * L / strips;
    double rad = R;
    if (x > x_nose - nose) {
      const double s = (x - (x_nose - nose)) / nose;
      rad = R * std::sqrt(std::max(0.0, 1.0 - s * s));
    } else if (x < x_tail + tail) {
      const double s = (x_tail + tail - x) / tail;
      rad = R + s * (0.5 * tail_d - R);
    }
    h.strip_x.push_back(x);
    h.strip_dx.push_back(L / strips);
    h.strip_radius.push_back(rad);
  }
}

double hull_volume(const Hull& h, double* centroid_x) {
  double V = 0.0, Vx = 0.0;
  for (std::size_t i = 0; i < h.strip_x.size(); ++i) {
    const double dV = kPi * h.strip_radius[i] * h.strip_radius[i] * h.strip_dx[i];
    V += dV;
    Vx += dV * h.strip_x[i];
  }
  if (centroid_x) *centroid_x = V > 0 ? Vx / V : 0.0;
  return V;
}

Mat6 hull_added_mass(const Hull& h, double rho, double volume) {
  double m0 = 0.0, m1 = 0.0, m2 = 0.0;  // integrals of m_a, x m_a, x^2 m_a
  for (std::size_t i = 0; i < h.strip_x.size(); ++i) {
    const double ma = rho * kPi * h.strip_radius[i] * h.strip_radius[i] * h.strip_dx[i], x = h.strip_x[i];
    m0 += ma;
    m1 += x * ma;
    m2 += x * x * ma;
  }
  // Lamb's k1 for a prolate spheroid of eccentricity e (a = L/2, b = D/2): alpha0 = 2(1-e^2)/e^3 (atanh e - e).
  const double a = 0.5 * h.length, b = 0.5 * h.diameter;
  double k1 = 0.5;
  if (a > b) {
    const double e = std::sqrt(1.0 - (b * b) / (a * a));
    const double alpha0 = 2.0 * (1.0 - e * e) / (e * e * e) * (std::atanh(e) - e);
    k1 = alpha0 / (2.0 - alpha0);
  }
  Mat6 M = Mat6::Zero();
  M(0, 0) = k1 * rho * volume;
  M(1, 1) = M(2, 2) = m0;
  M(1, 5) = M(5, 1) = m1;    // sway-yaw: v + x r
  M(2, 4) = M(4, 2) = -m1;   // heave-pitch: w - x q
  M(4, 4) = M(5, 5) = m2;
  return M;
}

}  // namespace towsim
