#include "towsim/physics/lifting_surface.hpp"

#include <algorithm>
#include <cmath>

namespace towsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

SurfaceCoefficients attached_coefficients(const LiftingSurface& s, double alpha) {
  const double cl = s.lift_slope * alpha + (s.crossflow_drag_coeff / s.aspect_ratio) * alpha * std::abs(alpha);
  return {cl, s.drag_coeff_zero + cl * cl / (kPi * s.oswald * s.aspect_ratio)};
}

// Viterna & Corrigan for a in [a_s / 2, pi / 2], matched to the attached coefficients at a_s; a flat plate
// of normal coefficient C_D,max beyond pi / 2 (reverse flow), which meets it there in value and slope.
SurfaceCoefficients post_stall_coefficients(const LiftingSurface& s, double a) {
  const double cd_max = 1.11 + 0.018 * std::min(s.aspect_ratio, 50.0);
  const double sa = std::sin(a), ca = std::cos(a);
  if (a > 0.5 * kPi) return {cd_max * sa * ca, cd_max * sa * sa + s.drag_coeff_zero * ca * ca};
  const double ss = std::sin(s.stall_angle), cs = std::cos(s.stall_angle);
  const SurfaceCoefficients at_stall = attached_coefficients(s, s.stall_angle);
  const double a2 = (at_stall.lift - cd_max * ss * cs) * ss / (cs * cs);
  const double b2 = (at_stall.drag - cd_max * ss * ss) / cs;
  return {cd_max * sa * ca + a2 * ca * ca / sa, cd_max * sa * sa + b2 * ca};
}

}  // namespace

SurfaceCoefficients surface_coefficients(const LiftingSurface& s, double alpha) {
  const double a = std::abs(alpha), sign = alpha < 0.0 ? -1.0 : 1.0;
  const double width = stall_blend_half_width(s);
  const double t = (a - s.stall_angle + width) / (2.0 * width);
  if (t <= 0.0) return attached_coefficients(s, alpha);
  const SurfaceCoefficients post = post_stall_coefficients(s, a);
  if (t >= 1.0) return {sign * post.lift, post.drag};
  const SurfaceCoefficients att = attached_coefficients(s, a);
  const double w = t * t * (3.0 - 2.0 * t);
  return {sign * ((1.0 - w) * att.lift + w * post.lift), (1.0 - w) * att.drag + w * post.drag};
}

Eigen::Vector3d surface_force(const LiftingSurface& s, double delta, const Eigen::Vector3d& u_b, double rho) {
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
