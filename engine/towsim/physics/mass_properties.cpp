#include "towsim/physics/mass_properties.hpp"

#include <algorithm>

namespace towsim {

MassProperties vehicle_mass_properties(const Vehicle& v, double rho, const double* tanks, double fuel_fill) {
  MassProperties mp;
  // First moments, then inertia about the origin, then shifted to the CG.
  double m = v.fixed_mass;
  Eigen::Vector3d s = v.fixed_mass * v.fixed_cg_b;
  const Eigen::Matrix3d S0 = skew(v.fixed_cg_b);
  Eigen::Matrix3d I_o = v.fixed_inertia_cg - v.fixed_mass * S0 * S0;
  auto point = [&](double mi, const Eigen::Vector3d& r) {
    m += mi;
    s += mi * r;
    const Eigen::Matrix3d S = skew(r);
    I_o -= mi * S * S;
  };
  for (std::size_t i = 0; i < v.tanks.size(); ++i)
    point(rho * std::clamp(tanks[i], 0.0, v.tanks[i].capacity), v.tanks[i].position_b);
  const double f = std::clamp(fuel_fill, 0.0, 1.0);
  mp.fuel_mass = f * v.fuel.volume * v.fuel.fuel_density;
  point(mp.fuel_mass + (1.0 - f) * v.fuel.volume * rho, v.fuel.position_b);
  mp.mass = m;
  mp.cg_b = s / m;
  const Eigen::Matrix3d Sg = skew(mp.cg_b);
  mp.inertia_cg = I_o + m * Sg * Sg;
  mp.M_rb = rigid_body_mass(m, mp.cg_b, mp.inertia_cg);
  return mp;
}

}  // namespace towsim
