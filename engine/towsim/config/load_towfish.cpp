// Reads the towfish section: mass properties, hull, depressor wing, tail fins, actuators and autopilot.
#include <Eigen/Dense>
#include <cmath>

#include "towsim/config/load_model.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim::config {

namespace {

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

// Hull radius profile: elliptic nose, parallel middle body, conical tail; strips for cross-flow drag.
void make_strips(Towfish& f, double nose, double tail, double tail_d) {
  constexpr int kStrips = 32;
  const double L = f.length, R = 0.5 * f.diameter, x_nose = 0.5 * L, x_tail = -0.5 * L;
  f.strip_x.clear();
  f.strip_weight_diameter.clear();
  for (int i = 0; i < kStrips; ++i) {
    const double x = x_tail + (i + 0.5) * L / kStrips;
    double r = R;
    if (x > x_nose - nose) {
      const double s = (x - (x_nose - nose)) / nose;
      r = R * std::sqrt(std::max(0.0, 1.0 - s * s));
    } else if (x < x_tail + tail) {
      const double s = (x_tail + tail - x) / tail;
      r = R + s * (0.5 * tail_d - R);
    }
    f.strip_x.push_back(x);
    f.strip_weight_diameter.push_back(2.0 * r * L / kStrips);
  }
}

// Fin deflection per unit (roll, pitch, yaw) command: pseudo-inverse of the fins' unit moment
// directions, each column scaled so that the most deflected fin moves 1 rad per rad of command.
void make_mixing(Towfish& f) {
  const int nf = f.fins();
  Eigen::MatrixXd B(3, nf);
  for (int i = 0; i < nf; ++i) {
    const LiftingSurface& s = f.surfaces[i + 1];
    B.col(i) = s.position_b.cross(s.normal_b);
  }
  Eigen::MatrixXd mix = B.completeOrthogonalDecomposition().pseudoInverse();
  for (int k = 0; k < 3; ++k) {
    const double mx = mix.col(k).cwiseAbs().maxCoeff();
    if (mx > 1e-12) mix.col(k) /= mx;
  }
  f.fin_mixing = mix;
}

}  // namespace

void read_towfish(Section s, Towfish& f, const Environment& env) {
  f.mass = s.number("mass_kg", Limits::positive());
  f.displaced_volume = s.number("displaced_volume_m3", Limits::positive());
  f.cg_b = s.vec3("cg_m");
  const std::vector<double> I = s.numbers("inertia_kg_m2", Limits::positive(), 3);
  f.inertia_cg = Eigen::Vector3d(I[0], I[1], I.size() > 2 ? I[2] : I[1]).asDiagonal();
  if (I.size() != 3) s.problem("inertia_kg_m2", "must be [Ixx, Iyy, Izz] about the CG");
  Section am = s.sub("added_mass");
  f.added_mass << am.number("surge_kg", Limits::non_negative()), am.number("sway_kg", Limits::non_negative()),
      am.number("heave_kg", Limits::non_negative()), am.number("roll_kg_m2", Limits::non_negative()),
      am.number("pitch_kg_m2", Limits::non_negative()), am.number("yaw_kg_m2", Limits::non_negative());
  am.finish();
  f.tow_point_b = s.vec3("tow_point_m");

  // Hull
  Section h = s.sub("hull");
  f.length = h.number("length_m", Limits::positive());
  f.diameter = h.number("diameter_m", Limits::positive());
  const double nose = h.number("nose_length_m", Limits::positive());
  const double tail = h.number("tail_length_m", Limits::positive());
  const double tail_d = h.number("tail_diameter_m", Limits::non_negative());
  f.axial_drag_coeff = h.number("axial_drag_coeff", Limits::non_negative());
  f.hull_crossflow_drag_coeff = h.number("crossflow_drag_coeff", Limits::non_negative());
  f.body_lift_coeff = h.number("body_lift_coeff", 0.0, Limits::non_negative());
  f.body_lift_x = h.number("body_lift_x_m", 0.0, Limits::any());
  f.roll_damping = h.number("roll_damping_N_m_s2", 0.0, Limits::non_negative());
  if (nose + tail > f.length) h.problem("tail_length_m", "nose_length_m + tail_length_m exceeds length_m");
  if (tail_d > f.diameter) h.problem("tail_diameter_m", "larger than diameter_m");
  h.finish();
  make_strips(f, std::min(nose, f.length), std::min(tail, f.length), std::min(tail_d, f.diameter));

  // Depressor wing (surface 0), then the fins.
  f.surfaces.clear();
  {
    Section w = s.sub("wing");
    LiftingSurface ls;
    ls.name = "wing";
    ls.position_b = w.vec3("position_m");
    set_normal(w, "normal", ls);
    read_foil(w, ls);
    w.finish();
    f.surfaces.push_back(ls);
  }
  Section fin_common = s.sub("fin");
  LiftingSurface fin_template;
  read_foil(fin_common, fin_template);
  fin_common.finish();
  for (Section fs : s.list("fins")) {
    LiftingSurface ls = fin_template;
    ls.name = fs.text("name");
    ls.position_b = fs.vec3("position_m");
    set_normal(fs, "normal", ls);
    fs.finish();
    f.surfaces.push_back(ls);
  }
  if (f.fins() < 3) s.problem("fins", "at least 3 fins are needed for roll, pitch and yaw authority");
  for (std::size_t i = 1; i < f.surfaces.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (f.surfaces[i].name == f.surfaces[j].name) s.problem("fins", "surface name '" + f.surfaces[i].name + "' is used twice");

  // Autopilot
  Section c = s.sub("control");
  f.control.enabled = c.boolean("enabled", true);
  f.control.depth_setpoint = c.number("depth_setpoint_m", Limits::any());
  f.control.pitch_setpoint = c.number("pitch_setpoint_deg", 0.0, Limits::closed(-45.0, 45.0)) * kDeg;
  f.control.roll_setpoint = c.number("roll_setpoint_deg", 0.0, Limits::closed(-45.0, 45.0)) * kDeg;
  f.control.depth = read_pid(c.sub("depth"));
  f.control.pitch = read_pid(c.sub("pitch"));
  f.control.roll = read_pid(c.sub("roll"));
  f.control.yaw = c.has("yaw") ? read_pid(c.sub("yaw")) : Pid{};
  c.finish();
  s.finish();

  // Derived mass matrices and fin mixing.
  f.mass_rb = rigid_body_mass(f.mass, f.cg_b, f.inertia_cg);
  f.mass_total = f.mass_rb;
  if (env.fluid_loads) f.mass_total += f.added_mass.asDiagonal().toDenseMatrix();
  if (f.fins() >= 1) make_mixing(f);
}

}  // namespace towsim::config
