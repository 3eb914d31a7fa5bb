#include "towsim/config/load_model.hpp"

#include <cmath>

#include "towsim/model/number_text.hpp"
#include "towsim/physics/tow_point.hpp"

namespace towsim::config {

namespace {

void read_environment(Section s, Environment& env) {
  env.rho = s.number("water_density_kg_m3", 1025.0, Limits::positive());
  env.g = s.number("gravity_m_s2", 9.81, Limits::positive());
  env.current_n = s.vec3("current_m_s", Eigen::Vector3d::Zero());
  env.fluid_loads = s.boolean("fluid_loads", true);
  s.finish();
}

void read_cable(Section s, Cable& c) {
  if (s.has("link_lengths_m")) {
    c.link_length = s.numbers("link_lengths_m", Limits::positive());
    if (s.has("length_m") || s.has("links") || s.has("end_link_m"))
      s.problem("link_lengths_m", "give either link_lengths_m or length_m with links, not both");
  } else {
    const double length = s.number("length_m", Limits::positive());
    const long n = s.integer("links", 1, 100000);
    const bool has_end = s.has("end_link_m");
    const double end = s.number("end_link_m", 0.0, Limits::positive());
    if (has_end && n >= 3 && 2.0 * end < length) {
      // A shorter first and last link, the rest equal.
      c.link_length.assign(n, (length - 2.0 * end) / static_cast<double>(n - 2));
      c.link_length.front() = c.link_length.back() = end;
    } else {
      if (has_end) s.problem("end_link_m", "needs links >= 3 and 2 * end_link_m < length_m");
      c.link_length.assign(n, length / static_cast<double>(n));
    }
  }
  c.diameter = s.number("diameter_m", Limits::positive());
  c.mass_per_length = s.number("mass_kg_m", Limits::positive());
  c.wet_weight_per_length = s.number("wet_weight_N_m", Limits::any());
  c.added_mass_per_length = s.number("added_mass_kg_m", Limits::non_negative());
  Section ld = s.sub("loading");
  const std::string law = ld.choice("law", {"bare", "faired"});
  c.loading.law = law == "bare" ? CableLoading::Law::bare : CableLoading::Law::faired;
  c.loading.normal_drag_coeff = ld.number("normal_drag_coeff", Limits::non_negative());
  c.loading.tangential_drag_coeff = ld.number("tangential_drag_coeff", Limits::non_negative());
  if (c.loading.law == CableLoading::Law::faired) {
    // A freely trailing symmetric fairing turns its chord into the normal flow and lifts nothing; the
    // former law C_s d |u_n| (e x u_n) pushed the cable sideways even in a straight, symmetric tow
    // (docs/calibration.md, "The cable the trials used"). Only 0 is accepted until a law with the
    // fairing's misalignment as a state replaces it.
    if (ld.number("side_force_coeff", 0.0, Limits::any()) != 0.0)
      ld.problem("side_force_coeff", "must be 0: a freely trailing fairing aligns with the normal flow and gives no "
                                     "side force (the former law pushed sideways even in a straight tow)");
    c.loading.reference_diameter = ld.number("thickness_m", Limits::positive());
  } else {
    c.loading.reference_diameter = c.diameter;
  }
  ld.finish();
  s.finish();
}

// Variant sections (sphere, fixed) are validated whenever present, so that switching the type with
// --set keeps every key checked; only the chosen one is used. `docked` carries the towfish rigidly on the
// tow vehicle (zero scope: no cable).
void read_end_body(Section s, Model& m, Section& root) {
  const std::string type = s.choice("type", {"none", "sphere", "towfish", "fixed", "docked"});
  CableEnd& b = m.bottom;
  m.docked = type == "docked";
  b.type = type == "sphere"                          ? CableEnd::Type::sphere
           : type == "fixed"                         ? CableEnd::Type::anchor
           : (type == "towfish" || type == "docked") ? CableEnd::Type::towfish
                                                     : CableEnd::Type::free;
  if (b.type == CableEnd::Type::sphere || s.has("sphere")) {
    Section sp = s.sub("sphere");
    b.sphere.mass = sp.number("mass_kg", Limits::positive());
    b.sphere.added_mass = sp.number("added_mass_kg", Limits::non_negative());
    b.sphere.wet_weight = sp.number("wet_weight_N", Limits::any());
    b.sphere.drag_coeff = sp.number("drag_coeff", Limits::non_negative());
    const double d = sp.number("diameter_m", Limits::positive());
    b.sphere.area = 0.25 * 3.14159265358979323846 * d * d;
    sp.finish();
  }
  if (b.type == CableEnd::Type::anchor || s.has("fixed")) {
    Section fx = s.sub("fixed");
    b.anchor_n = fx.vec3("position_m");
    fx.finish();
  }
  if (b.type == CableEnd::Type::towfish || root.has("towfish")) read_towfish(root.sub("towfish"), b.towfish, m.env);
  s.finish();
}

// The top end: a prescribed tow point (the infinitely large tow vehicle, `tow_point:`), the tow vehicle
// (`vehicle:`), or an anchor.
void read_top_end(std::optional<Section> s, Model& m, Section& root) {
  CableEnd& t = m.top;
  t.type = CableEnd::Type::prescribed;
  if (s) {
    const std::string type = s->choice("type", {"prescribed", "vehicle", "anchor"}, "prescribed");
    t.type = type == "vehicle" ? CableEnd::Type::vehicle : type == "anchor" ? CableEnd::Type::anchor
                                                                            : CableEnd::Type::prescribed;
    if (t.type == CableEnd::Type::anchor || s->has("position_m")) t.anchor_n = s->vec3("position_m");
    s->finish();
  }
  if (t.type == CableEnd::Type::vehicle || root.has("vehicle")) read_vehicle(root.sub("vehicle"), t.vehicle, m.env);
}

void read_tow_point(Section s, TowPointMotion& tow) {
  const std::string motion = s.choice("motion", {"straight", "turn", "table"});
  tow.kind = motion == "straight" ? TowPointMotion::Kind::straight
             : motion == "turn"   ? TowPointMotion::Kind::turn
                                  : TowPointMotion::Kind::table;
  // Speed, heading and start depth: required for straight and turn; the table sets them itself, so they are
  // refused with it (docs/config.md: unknown keys under motion: table).
  const bool kn = s.has("speed_kn"), ms = s.has("speed_m_s");
  if (tow.kind == TowPointMotion::Kind::table) {
    for (const char* k : {"speed_kn", "speed_m_s", "heading_deg", "depth_m"})
      if (s.has(k)) s.problem(k, "unknown key under motion: table (the table gives the tow point's motion)");
  } else if (kn == ms) {
    s.problem(kn ? "speed_m_s" : "speed_kn", "give exactly one of speed_kn and speed_m_s");
  }
  const double speed_kn = s.number("speed_kn", 0.0, Limits::non_negative());
  const double speed_ms = s.number("speed_m_s", 0.0, Limits::non_negative());
  tow.speed = kn ? speed_kn * kKnot : speed_ms;
  tow.heading = s.number("heading_deg", 0.0, Limits::any()) * kDeg;
  tow.start_n = Eigen::Vector3d(0.0, 0.0, s.number("depth_m", 0.0, Limits::any()));
  if (tow.kind == TowPointMotion::Kind::turn || s.has("turn")) {
    Section t = s.sub("turn");
    tow.turn_radius = 0.5 * t.number("diameter_m", Limits::positive());
    tow.turn_sign = t.choice("direction", {"starboard", "port"}, "starboard") == "starboard" ? 1.0 : -1.0;
    tow.turn_start = t.number("start_s", Limits::non_negative());
    tow.turn_angle = t.number("angle_deg", 0.0, Limits::non_negative()) * kDeg;
    t.finish();
    if (tow.kind == TowPointMotion::Kind::turn && tow.speed <= 0.0)
      s.problem("speed_kn", "a turn needs a positive tow speed");
  }
  if (tow.kind == TowPointMotion::Kind::table || s.has("table")) {
    Section tb = s.sub("table");
    tow.table_t = tb.numbers("time_s", Limits::any(), 2);
    for (std::size_t i = 1; i < tow.table_t.size(); ++i)
      if (!(tow.table_t[i] > tow.table_t[i - 1])) {
        tb.problem("time_s", "times must increase strictly");
        break;
      }
    auto points = [&](const std::string& key) {
      std::vector<double> flat = tb.numbers(key, Limits::any(), 3);
      std::vector<Eigen::Vector3d> out;
      if (flat.size() != 3 * tow.table_t.size()) {
        tb.problem(key, "must hold 3 numbers (x, y, z) per time, flattened: expected " +
                            std::to_string(3 * tow.table_t.size()) + ", got " + std::to_string(flat.size()));
        return std::vector<Eigen::Vector3d>(tow.table_t.size(), Eigen::Vector3d::Zero());
      }
      for (std::size_t i = 0; i < tow.table_t.size(); ++i) out.emplace_back(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
      return out;
    };
    tow.table_p = points("position_m");
    tow.table_has_velocity = tb.has("velocity_m_s");
    tow.table_v = tow.table_has_velocity ? points("velocity_m_s") : natural_spline_slopes(tow.table_t, tow.table_p);
    if (tow.kind == TowPointMotion::Kind::table && !tow.table_p.empty()) tow.start_n = tow.table_p.front();
    tb.finish();
  }
  s.finish();
}

void read_limits(std::optional<Section> s, Simulation& sim) {
  if (!s) return;
  sim.towfish_roll_limit = s->number("towfish_roll_deg", 60.0, Limits::open(0.0, 180.0)) * kDeg;
  sim.towfish_min_speed = s->number("towfish_min_speed_m_s", 0.3, Limits::non_negative());
  sim.towfish_depth_error = s->number("towfish_depth_error_m", 10.0, Limits::positive());
  s->finish();
}

void read_initial(std::optional<Section> s, Initial& in) {
  if (!s) return;
  const std::string shape = s->choice("shape", {"trim", "straight", "arc"}, "trim");
  in.shape = shape == "trim" ? Initial::Shape::trim : shape == "straight" ? Initial::Shape::straight : Initial::Shape::arc;
  in.straight_angle = s->number("angle_deg", 90.0, Limits::closed(-90.0, 90.0)) * kDeg;
  s->finish();
}

// esdirk3 defaults (docs/config.md, bench_implicit): rtol 1e-4 holds the benchmark maneuvers' peak
// tension and depth within about 0.1 % of converged solutions; atol 1e-6 because the towfish's roll
// instability in a tight turn of the default study grows from perturbations of that size, which a looser
// atol lets the L-stable steps damp away (lost control missed); a largest step that lets a steady tow
// coast without stepping over the onset of a maneuver unseen.
constexpr double kImplicitRelTol = 1e-4, kImplicitAbsTol = 1e-6, kImplicitMaxStep = 5.0;

void read_simulation(Section s, Simulation& sim) {
  sim.duration = s.number("duration_s", Limits::positive());
  const std::size_t problems_before = s.problem_count();
  const std::string method = s.choice("integrator", {"rk4", "dopri5", "ros2", "esdirk3"}, "esdirk3");
  const bool chosen = s.problem_count() == problems_before;  // else no spurious errors about its keys
  sim.method = method == "rk4"       ? Simulation::Method::rk4
               : method == "ros2"    ? Simulation::Method::ros2
               : method == "esdirk3" ? Simulation::Method::esdirk3
                                     : Simulation::Method::dopri5;
  const bool implicit = sim.method == Simulation::Method::esdirk3;
  // Keys that the chosen integrator would not use are refused, not ignored.
  if (chosen && implicit && s.has("step_s"))
    s.problem("step_s", std::string(s.has("integrator") ? "esdirk3" : "esdirk3 (the default integrator)") +
                            " chooses its own steps: give relative_tolerance, absolute_tolerance or max_step_s, or a "
                            "fixed-step integrator (integrator: rk4) with step_s; remove the key "
                            "(--set simulation.step_s=null) to keep esdirk3");
  if (chosen && sim.method != Simulation::Method::ros2 && s.has("jacobian_refresh_steps"))
    s.problem("jacobian_refresh_steps", "used by integrator: ros2 only; remove the key "
                                        "(--set simulation.jacobian_refresh_steps=null)");
  sim.step = s.number("step_s", 0.01, Limits::positive());
  sim.rel_tol = s.number("relative_tolerance", implicit ? kImplicitRelTol : 1e-6, Limits::open_above(0.0, 1.0));
  sim.abs_tol = s.number("absolute_tolerance", implicit ? kImplicitAbsTol : 1e-6, Limits::positive());
  sim.max_step = s.number("max_step_s", implicit ? kImplicitMaxStep : 1.0, Limits::positive());
  if (chosen && !implicit && s.has("resolve_unstable_modes"))
    s.problem("resolve_unstable_modes", "used by integrator: esdirk3 only (the explicit integrators resolve every "
                                        "mode their step keeps stable); remove the key");
  sim.resolve_unstable_modes = s.boolean("resolve_unstable_modes", true);
  sim.jacobian_refresh = static_cast<int>(s.integer("jacobian_refresh_steps", 1, 1, 1000));
  sim.constraint_rate = s.number("constraint_rate_per_s", 5.0, Limits::non_negative());
  sim.drift_limit = s.number("drift_limit", 1e-3, Limits::positive());
  s.finish();
}

void read_output(std::optional<Section> s, Simulation& sim) {
  if (!s) return;
  sim.output_rate = s->number("rate_hz", 10.0, Limits::positive());
  sim.shape_interval = s->number("shape_interval_s", 10.0, Limits::positive());
  s->finish();
}

// Checks that need several keys at once.
void cross_check(Model& m, Section& root) {
  const double scope = m.cable.scope();
  const bool vehicle = m.top.type == CableEnd::Type::vehicle;
  const double top_depth = vehicle ? m.top.vehicle.depth_setpoint : m.tow.start_n.z();
  if (m.bottom.type == CableEnd::Type::towfish && !m.docked) {
    const double reach = top_depth + scope;
    if (m.bottom.towfish.control.depth_setpoint > reach) {
      Section t = root.sub("towfish").sub("control");
      t.infeasible("depth_setpoint_m", "deeper than the tow point depth plus the cable scope (" +
                                        number_text(reach) + " m): no cable shape can reach it");
    }
  }
  if (vehicle && m.initial.shape != Initial::Shape::trim)
    root.sub("initial").problem("shape", "a run with the tow vehicle starts from its trim: use 'trim'");
  if (m.docked && !vehicle)
    root.sub("end_body").problem("type", "'docked' carries the towfish on the tow vehicle: needs top_end.type: vehicle");
  if (!vehicle && m.cable.links() == 0) root.problem("cable", "a cable is needed unless a tow vehicle tows nothing");
  if (vehicle) {
    const Vehicle& v = m.top.vehicle;
    for (const BallastTank& t : v.tanks)
      for (const BallastTank::Command& c : t.schedule)
        if (c.start + c.duration > m.sim.duration + 1e-9)
          root.sub("vehicle").problem("tanks", "tank '" + t.name + "': a command from " + number_text(c.start) +
                                                   " s for " + number_text(c.duration) +
                                                   " s ends after simulation.duration_s (" +
                                                   number_text(m.sim.duration) + " s)");
    if (m.bottom.type == CableEnd::Type::anchor)
      root.sub("end_body").problem("type", "a tow vehicle cannot tow an anchored cable");
  }
  if (m.bottom.type == CableEnd::Type::anchor && !vehicle) {
    const double span = (m.bottom.anchor_n - m.tow.start_n).norm();
    if (span >= scope) root.sub("end_body").sub("fixed").problem("position_m", "farther from the tow point than the cable scope");
    // The starting arc lies in the plane of the span and the vertical: with the ends together it has no
    // plane, and the run diverged at t = 0 (state not finite).
    if (span < 1e-6 * scope)
      root.sub("end_body").sub("fixed").problem(
          "position_m", "at the tow point (" + number_text(span) + " m from it): the starting arc needs the ends apart, by at least 1e-6 of the scope");
    if (m.cable.links() < 2) root.sub("cable").problem("links", "a cable fixed at both ends needs at least 2 links");
    if (m.tow.speed != 0.0 || m.tow.kind != TowPointMotion::Kind::straight)
      root.sub("tow_point").problem("motion", "a cable fixed at both ends needs a tow point at rest");
  }
  if (m.tow.kind == TowPointMotion::Kind::table && !m.tow.table_t.empty() &&
      (m.tow.table_t.front() > 0.0 || m.tow.table_t.back() < m.sim.duration))
    root.sub("tow_point").sub("table").problem("time_s", "the table must cover t = 0 to simulation.duration_s");
  if (m.initial.shape == Initial::Shape::arc && m.bottom.type != CableEnd::Type::anchor)
    root.sub("initial").problem("shape", "'arc' is for a cable fixed at both ends");
  if (m.initial.shape == Initial::Shape::trim && m.bottom.type == CableEnd::Type::anchor)
    root.sub("initial").problem("shape", "a cable fixed at both ends has no tow trim: use 'arc'");
  if (m.initial.shape == Initial::Shape::straight && m.bottom.type == CableEnd::Type::anchor)
    root.sub("initial").problem("shape", "a straight line does not end at the anchor: use 'arc'");
  if (m.initial.shape == Initial::Shape::trim && !vehicle && m.tow.kind == TowPointMotion::Kind::table)
    root.sub("initial").problem("shape", "trim needs a straight or turn motion; with a table give "
                                         "initial.shape: straight");
}

}  // namespace

Model load_model(const Source& source, bool keep_text) {
  Reader reader(source);
  Section root = reader.root();
  Model m;
  m.name = root.has("name") ? root.text("name") : source.name();
  if (root.has("environment")) read_environment(root.sub("environment"), m.env);
  read_top_end(root.optional_sub("top_end"), m, root);
  const bool vehicle = m.top.type == CableEnd::Type::vehicle;
  if (!vehicle || root.has("end_body") || root.has("cable")) read_end_body(root.sub("end_body"), m, root);
  if (!vehicle || root.has("cable")) read_cable(root.sub("cable"), m.cable);
  else if (root.has("end_body") && !m.docked)  // a towfish with no cable would hang on nothing (0 links)
    root.problem("cable", "required key is missing: the end body hangs on it (end_body.type docked carries the towfish "
                          "without one)");
  if (m.docked || (vehicle && !root.has("end_body") && !root.has("cable"))) m.cable.link_length.clear();
  if (!vehicle || root.has("tow_point")) read_tow_point(root.sub("tow_point"), m.tow);
  read_initial(root.optional_sub("initial"), m.initial);
  read_simulation(root.sub("simulation"), m.sim);
  read_output(root.optional_sub("output"), m.sim);
  read_limits(root.optional_sub("limits"), m.sim);
  if (auto ph = root.optional_sub("phases")) {
    m.phases.settle = ph->number("settle_s", m.phases.settle, Limits::non_negative());
    m.phases.level_window = ph->number("level_window_s", m.phases.level_window, Limits::positive());
    // The level values are means over the samples in the window: one shorter than the output interval can
    // hold none, and they would all be NaN in a run that ends ok.
    if (m.sim.output_rate > 0.0 && m.phases.level_window > 0.0 && m.phases.level_window < 1.0 / m.sim.output_rate)
      ph->problem("level_window_s", "is shorter than the output interval 1 / output.rate_hz = " +
                                        number_text(1.0 / m.sim.output_rate) + " s: the window would hold no sample");
    ph->finish();
  }
  root.finish();
  reader.throw_if_any();
  cross_check(m, root);
  if (!reader.ok()) {
    try {
      reader.throw_if_any();
    } catch (const ConfigError& e) {
      throw CrossCheckError(e.problems());
    }
  }
  m.layout = make_layout(m);
  for (double L : m.cable.link_length) m.cable.inv_length_sq.push_back(1.0 / (L * L));
  if (keep_text) m.config_text = source.resolved_text();
  return m;
}

Model load_model_file(const std::string& path, const std::vector<std::string>& overrides) {
  return load_model(Source::from_file(path, overrides));
}

Model load_model_string(const std::string& yaml, const std::string& name, const std::vector<std::string>& overrides) {
  return load_model(Source::from_string(yaml, name, overrides));
}

}  // namespace towsim::config
