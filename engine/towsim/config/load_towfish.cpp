// Reads the towfish section: mass properties, hull, depressor wing, tail fins, actuators and autopilot.
#include <Eigen/Dense>
#include <cmath>

#include "towsim/config/load_model.hpp"
#include "towsim/config/read_parts.hpp"
#include "towsim/model/number_text.hpp"
#include "towsim/physics/rigid_body.hpp"

namespace towsim::config {

namespace {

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
  f.added_mass = read_added_mass(am);
  f.tow_point_b = s.vec3("tow_point_m");

  read_hull(s.sub("hull"), f.hull, false);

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
  f.control.depth_setpoint = c.number("depth_setpoint_m", Limits::positive());  // below the surface
  // The towfish has no free surface either: its hull and its surfaces' centres stay under water.
  double reach_up = 0.5 * f.hull.diameter;
  std::string highest = "the hull's radius";
  for (const LiftingSurface& ls : f.surfaces)
    if (-ls.position_b.z() > reach_up) {
      reach_up = -ls.position_b.z();
      highest = "the height of " + ls.name + "'s centre above the origin";
    }
  if (f.control.depth_setpoint > 0.0 && f.control.depth_setpoint < reach_up)
    c.problem("depth_setpoint_m", "must be at least " + highest + " (" + number_text(reach_up) +
                                      " m): the towfish would break the surface, which the model does not represent");
  f.control.pitch_setpoint = c.number("pitch_setpoint_deg", 0.0, Limits::closed(-45.0, 45.0)) * kDeg;
  f.control.roll_setpoint = c.number("roll_setpoint_deg", 0.0, Limits::closed(-45.0, 45.0)) * kDeg;
  f.control.depth = read_pid(c.sub("depth"));
  f.control.pitch = read_pid(c.sub("pitch"));
  f.control.roll = read_pid(c.sub("roll"));
  f.control.yaw = c.has("yaw") ? read_pid(c.sub("yaw")) : Pid{};
  if (c.has("gain_schedule")) {
    Section g = c.sub("gain_schedule");
    f.control.schedule_speed = g.number("speed_m_s", Limits::positive());
    f.control.schedule_max = g.number("max_factor", 4.0, Limits::closed(1.0, 100.0));
    g.finish();
  }
  c.finish();
  s.finish();

  // Derived mass matrices and fin mixing.
  f.mass_rb = rigid_body_mass(f.mass, f.cg_b, f.inertia_cg);
  f.mass_total = f.mass_rb;
  if (env.fluid_loads) f.mass_total += f.added_mass;
  f.mass_total_inv = f.mass_total.inverse();
  if (f.fins() >= 1) make_mixing(f);
}

}  // namespace towsim::config
