// Force of a wing or fin from the local relative flow at its centre of pressure, with stall.
//
// Flow angle alpha_flow = atan2(w_p . n, -w_p . x), w_p the water velocity relative to the surface with its
// spanwise part removed, n the lift direction at positive incidence; alpha = alpha_flow + delta.
// Attached flow (Whicker & Fehlner): C_L = C_La alpha + (C_Dc / A) alpha |alpha|, C_D = C_D0 + C_L^2/(pi e A).
// Past the stall angle a_s (Viterna & Corrigan 1982, matched to the attached values at a_s):
//   C_L = C_Dmax sin a cos a + A2 cos^2 a / sin a,  C_D = C_Dmax sin^2 a + B2 cos a,  C_Dmax = 1.11 + 0.018 A,
// and beyond 90 deg (reverse flow) a flat plate C_L = C_Dmax sin a cos a, C_D = C_Dmax sin^2 a + C_D0 cos^2 a,
// which meets it at 90 deg in value and slope. The two join through a C1 smoothstep over a_s -+ 0.03 rad
// (C_L peaks at the stall angle at about C_La a_s); below a_s - 0.03 rad the attached law is exact.
// Lift acts along w_p x span, drag along w_p.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>

#include "towsim/model/model.hpp"

namespace towsim {

struct SurfaceCoefficients {
  double lift, drag;
};

SurfaceCoefficients surface_coefficients(const LiftingSurface& s, double alpha);

/// Half-width of the blend between the attached and the post-stall laws: min(0.03 rad, stall / 2). Below
/// stall_angle minus this the attached law is exact.
inline double stall_blend_half_width(const LiftingSurface& s) { return std::min(0.03, 0.5 * s.stall_angle); }

/// Force on the surface in body axes for deflection delta [rad] and the surface's velocity through the
/// water u_b (body axes) [m/s].
Eigen::Vector3d surface_force(const LiftingSurface& s, double delta, const Eigen::Vector3d& u_b, double rho);

}  // namespace towsim
