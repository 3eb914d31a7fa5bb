// Reads the `vehicle:` section (the tow vehicle, RMV): mass, hull, mast, near-surface terms, planes and
// rudder with their allocation, propulsion, ballast tanks, fuel bags, autopilot and guidance. Derives the
// hull volume and the strip-theory added mass, and checks that every channel's allocation pushes the way
// its loop expects.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "towsim/config/load_guidance.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/config/read_parts.hpp"
#include "towsim/model/number_text.hpp"
#include "towsim/model/tank_flow.hpp"
#include "towsim/physics/hull_loads.hpp"
#include "towsim/physics/lifting_surface.hpp"
#include "towsim/physics/mast.hpp"
#include "towsim/physics/propulsion.hpp"

namespace towsim::config {

namespace {

constexpr double kPi = 3.14159265358979323846;
const char* kChannelNames[kChannels] = {"roll", "pitch", "depth", "yaw"};

void read_mass(Section s, Vehicle& v) {
  v.fixed_mass = s.number("fixed_mass_kg", Limits::positive());
  v.fixed_cg_b = s.vec3("fixed_cg_m");
  const std::vector<double> I = s.numbers("fixed_inertia_kg_m2", Limits::positive(), 3);
  if (I.size() != 3) s.problem("fixed_inertia_kg_m2", "must be [Ixx, Iyy, Izz] about the fixed mass's CG");
  v.fixed_inertia_cg = Eigen::Vector3d(I[0], I.size() > 1 ? I[1] : I[0], I.size() > 2 ? I[2] : I[0]).asDiagonal();
  s.finish();
}

void read_mast(std::optional<Section> s, Vehicle& v) {
  if (!s) return;
  Mast& m = v.mast;
  m.present = true;
  m.x = s->number("x_m", Limits::any());
  m.height = s->number("height_m", Limits::positive());
  m.chord = s->number("chord_m", Limits::positive());
  m.thickness = s->number("thickness_m", Limits::positive());
  // Waterplane of a symmetric section of this chord and thickness (NACA 4-digit: 0.685 c t).
  m.section_area = s->number("section_area_m2", 0.685 * m.chord * m.thickness, Limits::positive());
  m.lift_slope = s->number("lift_slope_per_rad", Limits::non_negative());
  m.crossflow_drag_coeff = s->number("crossflow_drag_coeff", 1.1, Limits::non_negative());
  m.drag_coeff = s->number("drag_coeff", 0.1, Limits::non_negative());
  m.curvature_factor = s->number("curvature_factor", 1.0, Limits::non_negative());
  m.foot_z = -0.5 * v.hull.diameter;
  if (m.thickness > m.chord) s->problem("thickness_m", "thicker than chord_m");
  s->finish();
}

void read_near_surface(std::optional<Section> s, NearSurface& n) {
  if (!s) return;
  n.wave_drag_coeff = s->number("wave_drag_coeff", 0.0, Limits::non_negative());
  n.suction_coeff = s->number("suction_coeff", 0.0, Limits::any());
  n.pitch_moment_coeff = s->number("pitch_moment_coeff", 0.0, Limits::any());
  n.decay_length = s->number("decay_length_m", 1.0, Limits::positive());
  s->finish();
}

void read_surfaces(Section& s, Vehicle& v) {
  std::map<std::string, LiftingSurface> foils;
  if (auto f = s.optional_sub("foils")) {
    for (const auto& kv : f->keys()) {
      Section fs = f->sub(kv);
      LiftingSurface ls;
      read_foil(fs, ls);
      fs.finish();
      foils[kv] = ls;
    }
    f->finish();
  }
  std::vector<Section> list = s.list("surfaces");
  v.allocation.resize(static_cast<Eigen::Index>(list.size()), kChannels);
  v.allocation.setZero();
  int i = 0;
  for (Section& ss : list) {
    LiftingSurface ls;
    const std::string foil = ss.text("foil");
    if (foils.count(foil)) {
      ls = foils[foil];
    } else {
      ss.problem("foil", "no foil '" + foil + "' under vehicle.foils");
    }
    ls.name = ss.text("name");
    ls.position_b = ss.vec3("position_m");
    set_normal(ss, "normal", ls);
    Section al = ss.sub("allocation");
    for (int k = 0; k < kChannels; ++k) v.allocation(i, k) = al.number(kChannelNames[k], 0.0, Limits::any());
    al.finish();
    ss.finish();
    for (const LiftingSurface& other : v.surfaces)
      if (other.name == ls.name) s.problem("surfaces", "surface name '" + ls.name + "' is used twice");
    v.surfaces.push_back(ls);
    ++i;
  }
}

void read_propulsion(Section s, Propulsion& p) {
  Section pr = s.sub("propeller");
  p.diameter = pr.number("diameter_m", Limits::positive());
  p.rotors = static_cast<int>(pr.integer("rotors", 1, 1, 4));
  p.contra_rotating = pr.boolean("contra_rotating", true);
  p.wake_fraction = pr.number("wake_fraction", Limits::open_above(0.0, 1.0));
  p.thrust_deduction = pr.number("thrust_deduction", Limits::open_above(0.0, 1.0));
  p.crossflow_loss = pr.number("crossflow_loss", 0.0, Limits::closed(0.0, 1.0));
  p.position_b = pr.vec3("position_m");
  const bool poly = pr.has("wageningen_b"), table = pr.has("table");
  if (poly == table) pr.problem(poly ? "table" : "wageningen_b", "give exactly one of wageningen_b and table");
  if (poly) {
    Section w = pr.sub("wageningen_b");
    const int z = static_cast<int>(w.integer("blades", 2, 7));
    const double ae = w.number("area_ratio", Limits::closed(0.3, 1.05));
    const double pd = w.number("pitch_ratio", Limits::closed(0.5, 1.4));
    p.curves.j_max = w.number("j_max", 1.5, Limits::positive());
    w.finish();
    wageningen_b(z, ae, pd, p.curves);
  }
  if (table) {
    Section t = pr.sub("table");
    p.curves.table_j = t.numbers("J", Limits::non_negative(), 2);
    p.curves.table_kt = t.numbers("KT", Limits::any(), 2);
    p.curves.table_kq = t.numbers("KQ", Limits::any(), 2);
    if (p.curves.table_kt.size() != p.curves.table_j.size() || p.curves.table_kq.size() != p.curves.table_j.size())
      t.problem("KT", "J, KT and KQ must have the same length");
    for (std::size_t i = 1; i < p.curves.table_j.size(); ++i)
      if (!(p.curves.table_j[i] > p.curves.table_j[i - 1])) {
        t.problem("J", "must increase strictly");
        break;
      }
    p.curves.j_max = p.curves.table_j.back();
    t.finish();
  }
  pr.finish();

  Section e = s.sub("engine");
  Section pc = e.sub("power_curve");
  p.power_rpm = pc.numbers("rpm", Limits::positive(), 2);
  std::vector<double> kw = pc.numbers("power_kW", Limits::non_negative(), 2);
  if (kw.size() != p.power_rpm.size()) pc.problem("power_kW", "needs one power per rpm");
  for (std::size_t i = 1; i < p.power_rpm.size(); ++i)
    if (!(p.power_rpm[i] > p.power_rpm[i - 1])) {
      pc.problem("rpm", "must increase strictly");
      break;
    }
  p.power_max.clear();
  for (double k : kw) p.power_max.push_back(1e3 * k);
  p.power_max.resize(p.power_rpm.size(), 0.0);
  pc.finish();
  p.gear_ratio = e.number("gear_ratio", Limits::positive());
  p.efficiency = e.number("efficiency", {0.0, 1.0, true, false});
  p.shaft_inertia = e.number("shaft_inertia_kg_m2", Limits::positive());
  p.specific_fuel_consumption = e.number("sfc_kg_kWh", 0.25, Limits::non_negative()) / 3.6e6;
  e.finish();

  Section g = s.sub("governor");
  p.rpm_setpoint = g.number("rpm_setpoint", Limits::positive());
  p.governor_kp = g.number("kp_per_rpm", Limits::non_negative());
  p.governor_ki = g.number("ki_per_rpm_s", Limits::non_negative());
  p.limited_tolerance = g.number("limited_tolerance", 0.0, Limits::closed(0.0, 0.5));
  g.finish();
  s.finish();
}

void read_tanks(Section& parent, std::vector<BallastTank>& tanks) {
  if (!parent.has("tanks")) return;
  for (Section ts : parent.list("tanks")) {
    BallastTank t;
    t.name = ts.text("name");
    t.position_b = ts.vec3("position_m");
    t.capacity = ts.number("capacity_m3", Limits::positive());
    const double fill = ts.number("fill", Limits::closed(0.0, 1.0));
    t.initial = fill * t.capacity;
    if (ts.has("schedule"))
      for (Section c : ts.list("schedule")) {
        BallastTank::Command cmd;
        cmd.start = c.number("start_s", Limits::non_negative());
        cmd.duration = c.number("duration_s", Limits::positive());
        cmd.rate = c.number("rate_m3_s", Limits::any());
        c.finish();
        t.schedule.push_back(cmd);
      }
    t.flow = tank_flow(t);
    ts.finish();
    for (const BallastTank& o : tanks)
      if (o.name == t.name) parent.problem("tanks", "tank name '" + t.name + "' is used twice");
    tanks.push_back(t);
  }
}

// Every channel with a loop must move the vehicle the way the loop assumes (positive roll moment, nose-up
// moment, downforce, starboard yaw moment per positive command), checked at 1 m/s ahead.
void check_allocation(Section& s, const Vehicle& v, double rho) {
  constexpr double kDelta = 1e-3;
  const int wanted[kChannels] = {3, 4, 2, 5};
  for (int k = 0; k < kChannels; ++k) {
    Vec6 G = Vec6::Zero();
    for (int i = 0; i < v.surface_count(); ++i) {
      const LiftingSurface& ls = v.surfaces[i];
      const Eigen::Vector3d u(1.0, 0.0, 0.0);
      const Eigen::Vector3d F = (surface_force(ls, kDelta, u, rho) - surface_force(ls, -kDelta, u, rho)) / (2 * kDelta);
      G.head<3>() += v.allocation(i, k) * F;
      G.tail<3>() += v.allocation(i, k) * ls.position_b.cross(F);
    }
    const Pid& p = v.loops[k];
    const bool active = p.kp != 0.0 || p.ki != 0.0 || p.kd != 0.0;
    if (active && !(G[wanted[k]] > 0.0))
      s.problem("surfaces", std::string("the allocation of the ") + kChannelNames[k] +
                                " channel " + (G[wanted[k]] == 0.0 ? "moves no surface" : "pushes the wrong way") +
                                " although its loop has gains (a positive command must give a positive " +
                                (k == kChDepth ? "downforce" : k == kChPitch ? "nose-up moment" : k == kChRoll ? "roll moment" : "yaw moment") + ")");
  }
}

}  // namespace

void read_vehicle(Section s, Vehicle& v, const Environment& env) {
  read_mass(s.sub("mass"), v);
  read_hull(s.sub("hull"), v.hull, true);
  v.hull_volume = hull_volume(v.hull);
  v.tow_point_b = s.vec3("tow_point_m");
  v.inertia_scale = s.number("inertia_scale", 1.0, Limits::positive());

  Section c = s.sub("control");
  v.control_enabled = c.boolean("enabled", true);
  v.depth_setpoint = c.number("depth_setpoint_m", Limits::positive());
  // The hull's buoyancy is that of the whole hull: a set point that lifts it through the surface is outside
  // what the model represents.
  if (v.depth_setpoint > 0.0 && v.depth_setpoint < 0.5 * v.hull.diameter)
    c.problem("depth_setpoint_m", "must be at least the hull's radius (" + number_text(0.5 * v.hull.diameter) +
                                      " m): the hull would break the surface, which the model does not represent");
  v.pitch_setpoint = c.number("pitch_setpoint_deg", 0.0, Limits::closed(-30.0, 30.0)) * kDeg;
  v.roll_setpoint = c.number("roll_setpoint_deg", 0.0, Limits::closed(-30.0, 30.0)) * kDeg;
  v.loops.assign(kChannels, Pid{});
  for (int k = 0; k < kChannels; ++k)
    if (c.has(kChannelNames[k])) v.loops[k] = read_pid(c.sub(kChannelNames[k]));
  c.finish();

  read_mast(s.optional_sub("mast"), v);
  read_near_surface(s.optional_sub("near_surface"), v.near_surface);
  read_surfaces(s, v);
  read_propulsion(s.sub("propulsion"), v.propulsion);
  read_tanks(s, v.tanks);

  Section f = s.sub("fuel");
  v.fuel.volume = f.number("volume_m3", Limits::non_negative());
  v.fuel.initial_fill = f.number("fill", Limits::closed(0.0, 1.0));
  v.fuel.fuel_density = f.number("density_kg_m3", 800.0, Limits::positive());
  v.fuel.position_b = f.vec3("position_m");
  f.finish();

  Section am = s.sub("added_mass");
  if (am.boolean("from_strips", false)) {
    v.added_mass = hull_added_mass(v.hull, env.rho, v.hull_volume);
    v.mast_strips = true;  // the mast's strips at the immersion of each evaluation, not at the nominal one
    v.added_mass(3, 3) += am.number("roll_kg_m2", Limits::non_negative());
    am.finish();
  } else {
    v.added_mass = read_added_mass(am);
  }

  if (auto g = s.optional_sub("guidance")) read_guidance(*g, v);
  if (auto l = s.optional_sub("limits")) {
    v.roll_limit = l->number("roll_deg", 60.0, Limits::open(0.0, 180.0)) * kDeg;
    v.mast_top_limit = l->number("mast_top_depth_m", 0.0, Limits::non_negative());
    l->finish();
  } else {
    v.roll_limit = 60.0 * kDeg;
  }
  v.broach_depth = 0.5 * v.hull.diameter;
  // A set point that puts the mast's top under water cannot be flown: the run stops there (run.cpp).
  if (v.mast.present && v.depth_setpoint > 0.0) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(v.pitch_setpoint, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(v.roll_setpoint, Eigen::Vector3d::UnitX())).toRotationMatrix();
    const double top = mast_top_depth(v.mast, Eigen::Vector3d(0.0, 0.0, v.depth_setpoint), R);
    if (top > v.mast_top_limit)
      c.infeasible("depth_setpoint_m", "puts the mast's top " + number_text(top) +
                                           " m under water, beyond vehicle.limits.mast_top_depth_m " +
                                           number_text(v.mast_top_limit) +
                                           ": the vehicle cannot fly there (its engine breathes through the mast)");
  }
  s.finish();
  check_allocation(s, v, env.rho);
}

}  // namespace towsim::config
