#include "towsim/config/read_parts.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "towsim/config/load_model.hpp"
#include "towsim/physics/hull_loads.hpp"

namespace towsim::config {

constexpr double kPi = 3.14159265358979323846;

Actuator read_actuator(Section s) {
  Actuator a;
  a.natural_frequency = s.number("natural_frequency_rad_s", Limits::positive());
  a.damping = s.number("damping", Limits::positive());
  a.rate_limit = s.number("rate_limit_deg_s", Limits::positive()) * kDeg;
  a.deflection_limit = s.number("deflection_limit_deg", Limits::open(0.0, 90.0)) * kDeg;
  s.finish();
  return a;
}

// Reads the aerodynamic properties of a surface; position and normal come from the caller.
void read_foil(Section& s, LiftingSurface& ls) {
  ls.area = s.number("area_m2", Limits::positive());
  ls.aspect_ratio = s.number("aspect_ratio", Limits::positive());
  ls.lift_slope = s.number("lift_slope_per_rad", Limits::positive());
  ls.crossflow_drag_coeff = s.number("crossflow_drag_coeff", 0.56, Limits::non_negative());
  ls.stall_angle = s.number("stall_angle_deg", Limits::open(0.0, 90.0)) * kDeg;
  ls.drag_coeff_zero = s.number("drag_coeff_zero", Limits::non_negative());
  ls.oswald = s.number("oswald", 0.8, {0.0, 1.0, true, false});
  ls.actuator = read_actuator(s.sub("actuator"));
}

void set_normal(Section& s, const std::string& key, LiftingSurface& ls) {
  Eigen::Vector3d n = s.vec3(key);
  if (std::abs(n.norm() - 1.0) > 1e-6 || std::abs(n.x()) > 1e-9) {
    s.problem(key, "must be a unit vector normal to the body x axis");
    n = Eigen::Vector3d::UnitZ();
  }
  ls.normal_b = n;
  ls.span_b = Eigen::Vector3d::UnitX().cross(n);
}

Pid read_pid(Section s) {
  Pid k;
  k.kp = s.number("kp", 0.0, Limits::any());
  k.ki = s.number("ki", 0.0, Limits::any());
  k.kd = s.number("kd", 0.0, Limits::any());
  k.feed_forward = s.number("feed_forward_deg", 0.0, Limits::any()) * kDeg;
  k.integrator_limit = s.number("integrator_limit_deg", 30.0, Limits::positive()) * kDeg;
  s.finish();
  return k;
}

void read_hull(Section h, Hull& hull, bool origin_at_centroid) {
  hull.length = h.number("length_m", Limits::positive());
  hull.diameter = h.number("diameter_m", Limits::positive());
  const double nose = h.number("nose_length_m", Limits::positive());
  const double tail = h.number("tail_length_m", Limits::positive());
  const double tail_d = h.number("tail_diameter_m", Limits::non_negative());
  hull.axial_drag_coeff = h.number("axial_drag_coeff", Limits::non_negative());
  hull.crossflow_drag_coeff = h.number("crossflow_drag_coeff", Limits::non_negative());
  hull.body_lift_coeff = h.number("body_lift_coeff", 0.0, Limits::non_negative());
  hull.body_lift_x = h.number("body_lift_x_m", 0.0, Limits::any());
  hull.roll_damping = h.number("roll_damping_N_m_s2", 0.0, Limits::non_negative());
  if (nose + tail > hull.length) h.problem("tail_length_m", "nose_length_m + tail_length_m exceeds length_m");
  if (tail_d > hull.diameter) h.problem("tail_diameter_m", "larger than diameter_m");
  h.finish();
  const double n = std::min(nose, hull.length), t = std::min(tail, hull.length), d = std::min(tail_d, hull.diameter);
  hull.nose_x = 0.5 * hull.length;
  make_hull_strips(hull, n, t, d);
  if (origin_at_centroid) {
    double xc = 0.0;
    hull_volume(hull, &xc);
    hull.nose_x -= xc;
    make_hull_strips(hull, n, t, d);
  }
}

Mat6 read_added_mass(Section& am) {
  Mat6 M = Mat6::Zero();
  const char* diag[] = {"surge_kg", "sway_kg", "heave_kg", "roll_kg_m2", "pitch_kg_m2", "yaw_kg_m2"};
  for (int i = 0; i < 6; ++i) M(i, i) = am.number(diag[i], Limits::non_negative());
  M(1, 5) = M(5, 1) = am.number("sway_yaw_kg_m", 0.0, Limits::any());
  M(2, 4) = M(4, 2) = am.number("heave_pitch_kg_m", 0.0, Limits::any());
  M(1, 3) = M(3, 1) = am.number("sway_roll_kg_m", 0.0, Limits::any());
  am.finish();
  if (M.llt().info() != Eigen::Success)
    am.problem("sway_kg", "the added-mass matrix with its couplings is not positive definite");
  return M;
}

}  // namespace towsim::config
