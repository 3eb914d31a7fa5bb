#include "towsim/physics/lifting_surface.hpp"

#include <cmath>

namespace towsim {

SurfaceCoefficients surface_coefficients(const LiftingSurface& s, double alpha) {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kFlatPlateNormal = 1.2, kBlendWidth = 0.03;
  const double cl_att = s.lift_slope * alpha + (s.crossflow_drag_coeff / s.aspect_ratio) * alpha * std::abs(alpha);
  const double cd_att = s.drag_coeff_zero + cl_att * cl_att / (kPi * s.oswald * s.aspect_ratio);
  // Far below the stall the blend's exp is under half an ulp of 1 (exp(-40) = 4e-18), so the attached
  // coefficients are the exact result and the flat-plate ones need not be evaluated.
  const double blend_arg = (std::abs(alpha) - s.stall_angle) / kBlendWidth;
  if (blend_arg < -40.0) return {cl_att, cd_att};
  const double sa = std::sin(alpha), ca = std::cos(alpha);
  const double cl_flat = kFlatPlateNormal * sa * ca;
  const double cd_flat = s.drag_coeff_zero + kFlatPlateNormal * sa * sa;
  const double attached = 1.0 / (1.0 + std::exp(blend_arg));
  return {attached * cl_att + (1.0 - attached) * cl_flat, attached * cd_att + (1.0 - attached) * cd_flat};
}

Eigen::Vector3d surface_force(const LiftingSurface& s, double delta, const Eigen::Vector3d& u_b, double rho) {
  constexpr double kPi = 3.14159265358979323846;
  const Eigen::Vector3d w = -u_b;
  const Eigen::Vector3d w_p = w - w.dot(s.span_b) * s.span_b;
  const double speed = w_p.norm();
  if (speed < 1e-9) return Eigen::Vector3d::Zero();
  // atan2 is in [-pi, pi] and a deflection within its limit is below pi/2, so one turn brings alpha back
  // into [-pi, pi], with a subtraction that is exact there (Sterbenz), as std::remainder's result is.
  double alpha = std::atan2(w_p.dot(s.normal_b), -w_p.x()) + delta;
  if (alpha > kPi)
    alpha -= 2.0 * kPi;
  else if (alpha < -kPi)
    alpha += 2.0 * kPi;
  if (std::abs(alpha) > kPi) alpha = std::remainder(alpha, 2.0 * kPi);
  const SurfaceCoefficients c = surface_coefficients(s, alpha);
  const Eigen::Vector3d w_hat = w_p / speed;
  return 0.5 * rho * speed * speed * s.area * (c.lift * w_hat.cross(s.span_b) + c.drag * w_hat);
}

}  // namespace towsim
