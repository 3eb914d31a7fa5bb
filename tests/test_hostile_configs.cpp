// Hostile run configurations (issue 11), section by section: unknown keys under every section and every
// variant, counts and sizes that are NaN, infinite, huge, negative or zero, schedules out of range, parts
// of the tow vehicle, its guidance, tanks and fuel that do not fit together, and waypoint files that are
// not files. Each is `towsim check` of a shipped configuration with --set overrides: exit 2 (or 4, 7 as
// documented) and a message naming the file (--set), the key and the value.
#include <catch2/catch.hpp>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "hostile_support.hpp"

namespace {

using towsim::test::HostileCase;

const std::string kCoupled = std::string(TOWSIM_CONFIG_DIR) + "/default.yaml";
const std::string kPrescribed = std::string(TOWSIM_CONFIG_DIR) + "/prescribed.yaml";
const std::string kFigure8 = std::string(TOWSIM_CONFIG_DIR) + "/figure8.yaml";
const std::string kSurvey = std::string(TOWSIM_CONFIG_DIR) + "/survey.yaml";

// `towsim check CONFIG --set 'a' --set 'b' ...` (each assignment one shell word).
std::string check(const std::string& config, const std::vector<std::string>& sets) {
  std::string args = "check " + config;
  for (const auto& s : sets) args += " --set '" + s + "'";
  return args;
}

std::string unknown(const std::string& key, const std::string& value) {
  return "key '" + key + "' = '" + value + "': unknown key";
}

}  // namespace

TEST_CASE("hostile configurations: an unknown key under every section and variant is named", "[cli][hostile][config]") {
  const std::vector<HostileCase> corpus = {
      {check(kPrescribed, {"environment.salinity=35"}), 2, unknown("environment.salinity", "35")},
      // A misspelling is answered with the key it is nearest to; a key near none, without a guess.
      {check(kPrescribed, {"cable.lenght_m=100"}), 2,
       "key 'cable.lenght_m' = '100': unknown key (not used by towsim; check its spelling: did you mean 'length_m'?)"},
      {check(kPrescribed, {"cable.zzz=1"}), 2, "key 'cable.zzz' = '1': unknown key (not used by towsim; check its spelling)\n"},
      {check(kPrescribed, {"cable.loading.roughness=1"}), 2, unknown("cable.loading.roughness", "1")},
      // faired-only keys under the bare law (the included file's line)
      {check(kPrescribed, {"cable.loading.law=bare"}), 2, "faired-17mm.yaml:9: key 'cable.loading.thickness_m' = '0.03': unknown key"},
      {check(kPrescribed, {"cable.link_lengths_m=[1, 2, 3]"}), 2, "give either link_lengths_m or length_m with links, not both"},
      {check(kPrescribed, {"end_body.colour=red"}), 2, unknown("end_body.colour", "red")},
      // A key of a section the configuration lacks makes that section: one error naming the key, not one per
      // key the section would need (44 of them for a vehicle on the prescribed tow point, each "--set").
      {check(kPrescribed, {"end_body.sphere.mass_kg=1"}), 2,
       "1 configuration error:\n  --set: key 'end_body.sphere.mass_kg' = '1': this configuration has no 'end_body.sphere', "
       "so setting it makes one, which lacks what 'end_body.sphere' must have (is the key meant for another configuration?); "
       "missing: added_mass_kg, wet_weight_N, drag_coeff, diameter_m\n"},
      {check(kPrescribed, {"vehicle.propulsion.governor.rpm_setpoint=2000"}), 2,
       "1 configuration error:\n  --set: key 'vehicle.propulsion.governor.rpm_setpoint' = '2000': this configuration has no 'vehicle'"},
      {check(kPrescribed, {"towfish.hull.fairing=1"}), 2, unknown("towfish.hull.fairing", "1")},
      {check(kPrescribed, {"towfish.wing.actuator.backlash_deg=1"}), 2, unknown("towfish.wing.actuator.backlash_deg", "1")},
      {check(kPrescribed, {"towfish.fin.position_m=[0, 0, 0]"}), 2, unknown("towfish.fin.position_m", "(sequence)")},
      {check(kPrescribed, {"towfish.fins.0.area_m2=1"}), 2, unknown("towfish.fins.0.area_m2", "1")},
      {check(kPrescribed, {"towfish.added_mass.heave=1"}), 2, unknown("towfish.added_mass.heave", "1")},
      {check(kPrescribed, {"towfish.control.yaw.setpoint_deg=3"}), 2, unknown("towfish.control.yaw.setpoint_deg", "3")},
      {check(kPrescribed, {"tow_point.turn.radius_m=10"}), 2, unknown("tow_point.turn.radius_m", "10")},
      {check(kPrescribed, {"initial.length_m=3"}), 2, unknown("initial.length_m", "3")},
      {check(kPrescribed, {"simulation.tolerance=1e-6"}), 2, unknown("simulation.tolerance", "1e-6")},
      {check(kPrescribed, {"output.histories=false"}), 2, unknown("output.histories", "false")},
      {check(kPrescribed, {"limits.roll_deg=3"}), 2, unknown("limits.roll_deg", "3")},
      {check(kPrescribed, {"phases.window=3"}), 2, unknown("phases.window", "3")},
      {check(kPrescribed, {"include=cables/bare-17mm.yaml"}), 2, unknown("include", "cables/bare-17mm.yaml")},
      {check(kCoupled, {"top_end.speed_kn=3"}), 2, unknown("top_end.speed_kn", "3")},
      {check(kCoupled, {"vehicle.colour=grey"}), 2, unknown("vehicle.colour", "grey")},
      {check(kCoupled, {"vehicle.mass.ballast_kg=10"}), 2, unknown("vehicle.mass.ballast_kg", "10")},
      {check(kCoupled, {"vehicle.hull.fairing=1"}), 2, unknown("vehicle.hull.fairing", "1")},
      {check(kCoupled, {"vehicle.mast.sail_m2=1"}), 2, unknown("vehicle.mast.sail_m2", "1")},
      {check(kCoupled, {"vehicle.near_surface.waves=1"}), 2, unknown("vehicle.near_surface.waves", "1")},
      {check(kCoupled, {"vehicle.foils.bow.position_m=[0, 0, 0]"}), 2, unknown("vehicle.foils.bow.position_m", "(sequence)")},
      {check(kCoupled, {"vehicle.surfaces.0.area_m2=1"}), 2, unknown("vehicle.surfaces.0.area_m2", "1")},
      {check(kCoupled, {"vehicle.surfaces.0.allocation.speed=1"}), 2, unknown("vehicle.surfaces.0.allocation.speed", "1")},
      {check(kCoupled, {"vehicle.propulsion.battery=1"}), 2, unknown("vehicle.propulsion.battery", "1")},
      {check(kCoupled, {"vehicle.propulsion.propeller.wageningen_b.skew=1"}), 2,
       unknown("vehicle.propulsion.propeller.wageningen_b.skew", "1")},
      {check(kCoupled, {"vehicle.propulsion.engine.power_curve.torque=[1, 2]"}), 2,
       unknown("vehicle.propulsion.engine.power_curve.torque", "(sequence)")},
      {check(kCoupled, {"vehicle.propulsion.governor.kd_per_rpm=1"}), 2, unknown("vehicle.propulsion.governor.kd_per_rpm", "1")},
      {check(kCoupled, {"vehicle.tanks.0.volume_m3=1"}), 2, unknown("vehicle.tanks.0.volume_m3", "1")},
      {check(kCoupled, {"vehicle.fuel.capacity_m3=1"}), 2, unknown("vehicle.fuel.capacity_m3", "1")},
      // A mapping that --set creates is --set's (it was blamed on the vehicle file that holds `control`).
      {check(kCoupled, {"vehicle.control.heading.kp=1"}), 2, "--set: key 'vehicle.control.heading' = '(mapping)': unknown key"},
      {check(kCoupled, {"vehicle.control.roll.kx=1"}), 2, unknown("vehicle.control.roll.kx", "1")},
      {check(kCoupled, {"vehicle.limits.pitch_deg=10"}), 2, unknown("vehicle.limits.pitch_deg", "10")},
      {check(kCoupled, {"vehicle.added_mass.surge_kg=10"}), 2, unknown("vehicle.added_mass.surge_kg", "10")},
      // Keys of another guidance mode than the one chosen
      {check(kCoupled, {"vehicle.guidance.lookahead_m=50"}), 2, unknown("vehicle.guidance.lookahead_m", "50")},
      {check(kCoupled, {"vehicle.guidance.interpolation=hold"}), 2, unknown("vehicle.guidance.interpolation", "hold")},
      {check(kCoupled, {"vehicle.guidance.turn.radius_m=100"}), 2, unknown("vehicle.guidance.turn.radius_m", "100")},
      {check(kCoupled, {"vehicle.guidance.mode=rudder", "vehicle.guidance.turn=null", "vehicle.guidance.rudder=[{time_s: 5, angle_deg: 1}]",
                        "vehicle.guidance.lookahead_m=50"}),
       2, unknown("vehicle.guidance.lookahead_m", "50")},
      {check(kFigure8, {"vehicle.guidance.survey={sweeps: 3}"}), 2, unknown("vehicle.guidance.survey", "(mapping)")},
      {check(kFigure8, {"vehicle.guidance.turn.diameter_m=5"}), 2, "key 'vehicle.guidance.turn' = '(mapping)': unknown key"},
      {check(kSurvey, {"vehicle.guidance.figure8.leg_length_m=3"}), 2, "key 'vehicle.guidance.figure8' = '(mapping)': unknown key"},
      {check(kFigure8, {"vehicle.guidance.schedule=[{time_s: 0, heading_deg: 0}]"}), 2,
       unknown("vehicle.guidance.schedule", "(sequence)")},
  };
  towsim::test::expect_all(corpus);
}

TEST_CASE("hostile configurations: counts and sizes that are NaN, infinite, huge, negative or zero", "[cli][hostile][config]") {
  const std::vector<HostileCase> corpus = {
      {check(kPrescribed, {"cable.links=nan"}), 2, "key 'cable.links' = 'nan': must be an integer"},
      {check(kPrescribed, {"cable.links=-1"}), 2, "key 'cable.links' = '-1': must be in [1, 100000]"},
      {check(kPrescribed, {"cable.links=0"}), 2, "key 'cable.links' = '0': must be in [1, 100000]"},
      {check(kPrescribed, {"cable.links=100001"}), 2, "key 'cable.links' = '100001': must be in [1, 100000]"},
      {check(kPrescribed, {"cable.links=2.5"}), 2, "key 'cable.links' = '2.5': must be an integer"},
      {check(kPrescribed, {"cable.links=0x10"}), 2, "key 'cable.links' = '0x10': must be an integer"},
      {check(kPrescribed, {"cable.length_m=0"}), 2, "key 'cable.length_m' = '0': must be > 0"},
      {check(kPrescribed, {"cable.length_m=.inf"}), 2, "key 'cable.length_m' = '.inf': must be a number"},
      {check(kPrescribed, {"cable.end_link_m=200"}), 2, "key 'cable.end_link_m' = '200': needs links >= 3 and 2 * end_link_m < length_m"},
      {check(kPrescribed, {"cable.length_m=null", "cable.links=null", "cable.link_lengths_m=[]"}), 2,
       "key 'cable.link_lengths_m' = '(sequence)': must be a list of at least 1 numbers"},
      {check(kPrescribed, {"cable.length_m=null", "cable.links=null", "cable.link_lengths_m=[1, -2]"}), 2,
       "key 'cable.link_lengths_m.1' = '-2': must be > 0"},
      {check(kPrescribed, {"cable.diameter_m=nan"}), 2, "key 'cable.diameter_m' = 'nan': must be a finite number"},
      {check(kPrescribed, {"simulation.duration_s=-1"}), 2, "key 'simulation.duration_s' = '-1': must be > 0"},
      {check(kPrescribed, {"simulation.duration_s=0"}), 2, "key 'simulation.duration_s' = '0': must be > 0"},
      {check(kPrescribed, {"simulation.duration_s=nan"}), 2, "key 'simulation.duration_s' = 'nan': must be a finite number"},
      {check(kPrescribed, {"simulation.duration_s=inf"}), 2, "key 'simulation.duration_s' = 'inf': must be a finite number"},
      {check(kPrescribed, {"simulation.integrator=rk4", "simulation.step_s=0"}), 2, "key 'simulation.step_s' = '0': must be > 0"},
      {check(kPrescribed, {"simulation.integrator=rk4", "simulation.step_s=-0.05"}), 2, "key 'simulation.step_s' = '-0.05': must be > 0"},
      {check(kPrescribed, {"simulation.max_step_s=0"}), 2, "key 'simulation.max_step_s' = '0': must be > 0"},
      {check(kPrescribed, {"simulation.integrator=esdirk3", "simulation.max_step_s=1e-12"}), 7, "integration steps"},
      {check(kPrescribed, {"simulation.jacobian_refresh_steps=0"}), 2, "key 'simulation.jacobian_refresh_steps' = '0': must be in [1, 1000]"},
      {check(kPrescribed, {"simulation.jacobian_refresh_steps=2.5"}), 2, "key 'simulation.jacobian_refresh_steps' = '2.5': must be an integer"},
      {check(kPrescribed, {"simulation.relative_tolerance=1"}), 2, "key 'simulation.relative_tolerance' = '1': must be in [0, 1)"},
      {check(kPrescribed, {"simulation.absolute_tolerance=0"}), 2, "key 'simulation.absolute_tolerance' = '0': must be > 0"},
      {check(kPrescribed, {"simulation.drift_limit=0"}), 2, "key 'simulation.drift_limit' = '0': must be > 0"},
      {check(kPrescribed, {"simulation.constraint_rate_per_s=-1"}), 2, "key 'simulation.constraint_rate_per_s' = '-1': must be >= 0"},
      {check(kPrescribed, {"output.rate_hz=nan"}), 2, "key 'output.rate_hz' = 'nan': must be a finite number"},
      {check(kPrescribed, {"output.shape_interval_s=0"}), 2, "key 'output.shape_interval_s' = '0': must be > 0"},
      {check(kPrescribed, {"output.shape_interval_s=1e-300"}), 7, "shape snapshots"},
      {check(kPrescribed, {"phases.settle_s=-1"}), 2, "key 'phases.settle_s' = '-1': must be >= 0"},
      {check(kPrescribed, {"phases.level_window_s=0"}), 2, "key 'phases.level_window_s' = '0': must be > 0"},
      {check(kPrescribed, {"limits.towfish_roll_deg=181"}), 2, "key 'limits.towfish_roll_deg' = '181': must be in (0, 180)"},
      {check(kPrescribed, {"limits.towfish_min_speed_m_s=-1"}), 2, "key 'limits.towfish_min_speed_m_s' = '-1': must be >= 0"},
      // strtod's hexadecimal ran 0x100 as 256 m.
      {check(kPrescribed, {"cable.length_m=0x100"}), 2, "key 'cable.length_m' = '0x100': must be a decimal number"},
      {check(kPrescribed, {"simulation.duration_s=0x1p4"}), 2, "must be a decimal number (no hexadecimal)"},
      {check(kPrescribed, {"towfish.mass_kg=0"}), 2, "key 'towfish.mass_kg' = '0': must be > 0"},
      {check(kPrescribed, {"towfish.inertia_kg_m2=[1, 2]"}), 2, "key 'towfish.inertia_kg_m2' = '(sequence)': must be a list of at least 3 numbers"},
      {check(kPrescribed, {"tow_point.depth_m=1e309"}), 2, "key 'tow_point.depth_m' = '1e309': is too large for a number"},
      {check(kPrescribed, {"towfish.control.depth_setpoint_m=1e6"}), 4,
       "key 'towfish.control.depth_setpoint_m' = '1e6': deeper than the tow point depth plus the cable scope"},
      {check(kCoupled, {"vehicle.propulsion.propeller.rotors=0"}), 2, "key 'vehicle.propulsion.propeller.rotors' = '0': must be in [1, 4]"},
      {check(kCoupled, {"vehicle.propulsion.propeller.rotors=1.5"}), 2, "key 'vehicle.propulsion.propeller.rotors' = '1.5': must be an integer"},
      {check(kCoupled, {"vehicle.propulsion.propeller.wageningen_b.blades=1e9"}), 2,
       "key 'vehicle.propulsion.propeller.wageningen_b.blades' = '1e9': must be in [2, 7]"},
      // A whole number written as a decimal is that integer (a table of float64 factor values gives 50.0).
      {check(kPrescribed, {"cable.links=24.0"}), 0, ": ok (24 links"},
      {check(kPrescribed, {"cable.links=2.4e1"}), 0, ": ok (24 links"},
      {check(kCoupled, {"vehicle.propulsion.propeller.wageningen_b.blades=1"}), 2,
       "key 'vehicle.propulsion.propeller.wageningen_b.blades' = '1': must be in [2, 7]"},
      {check(kCoupled, {"vehicle.propulsion.propeller.diameter_m=0"}), 2, "key 'vehicle.propulsion.propeller.diameter_m' = '0': must be > 0"},
      {check(kCoupled, {"vehicle.propulsion.engine.power_curve.rpm=[800]"}), 2,
       "key 'vehicle.propulsion.engine.power_curve.rpm' = '(sequence)': must be a list of at least 2 numbers"},
      {check(kCoupled, {"vehicle.propulsion.governor.rpm_setpoint=0"}), 2, "key 'vehicle.propulsion.governor.rpm_setpoint' = '0': must be > 0"},
      {check(kCoupled, {"vehicle.tanks.0.capacity_m3=0"}), 2, "key 'vehicle.tanks.0.capacity_m3' = '0': must be > 0"},
      {check(kCoupled, {"vehicle.tanks.0.fill=1.5"}), 2, "key 'vehicle.tanks.0.fill' = '1.5': must be in [0, 1]"},
      {check(kCoupled, {"vehicle.fuel.volume_m3=-1"}), 2, "key 'vehicle.fuel.volume_m3' = '-1': must be >= 0"},
      {check(kCoupled, {"vehicle.fuel.fill=-0.1"}), 2, "key 'vehicle.fuel.fill' = '-0.1': must be in [0, 1]"},
      {check(kCoupled, {"vehicle.fuel.density_kg_m3=0"}), 2, "key 'vehicle.fuel.density_kg_m3' = '0': must be > 0"},
      {check(kCoupled, {"vehicle.inertia_scale=0"}), 2, "key 'vehicle.inertia_scale' = '0': must be > 0"},
      {check(kCoupled, {"vehicle.mass.fixed_mass_kg=0"}), 2, "key 'vehicle.mass.fixed_mass_kg' = '0': must be > 0"},
      {check(kCoupled, {"vehicle.mass.fixed_inertia_kg_m2=[1, 2, 3, 4]"}), 2, "key 'vehicle.mass.fixed_inertia_kg_m2' = '(sequence)'"},
      {check(kCoupled, {"vehicle.limits.roll_deg=0"}), 2, "key 'vehicle.limits.roll_deg' = '0': must be in (0, 180)"},
      {check(kSurvey, {"vehicle.guidance.survey.sweeps=0"}), 2, "key 'vehicle.guidance.survey.sweeps' = '0': must be in [1, 10000]"},
      {check(kSurvey, {"vehicle.guidance.survey.sweeps=1e9"}), 2, "key 'vehicle.guidance.survey.sweeps' = '1e9': must be in [1, 10000]"},
      {check(kSurvey, {"vehicle.guidance.survey.sweeps=-3"}), 2, "key 'vehicle.guidance.survey.sweeps' = '-3': must be in [1, 10000]"},
      {check(kSurvey, {"vehicle.guidance.survey.waypoint_spacing_m=0"}), 2,
       "key 'vehicle.guidance.survey.waypoint_spacing_m' = '0': must be > 0"},
      // A fine spacing or a long pattern: millions of waypoints (it hung, and overflowed an int count).
      // (one problem: "needs at least two waypoints" followed it)
      {check(kSurvey, {"vehicle.guidance.survey.waypoint_spacing_m=1e-6"}), 2,
       "1 configuration error:\n  --set: key 'vehicle.guidance.survey.waypoint_spacing_m' = '1e-6': the pattern would have more than 1000000 waypoints"},
      {check(kSurvey, {"vehicle.guidance.survey.swath_length_m=1e12"}), 2,
       "key 'vehicle.guidance.survey.waypoint_spacing_m' = '50': the pattern would have more than 1000000 waypoints"},
      {check(kFigure8, {"vehicle.guidance.figure8.waypoint_spacing_m=1e-4"}), 2,
       "key 'vehicle.guidance.figure8.waypoint_spacing_m' = '1e-4': the pattern would have more than 1000000 waypoints"},
      {check(kFigure8, {"vehicle.guidance.figure8.leg_length_m=1e12"}), 2,
       "figure8.waypoint_spacing_m': the pattern would have more than 1000000 waypoints"},
      {check(kFigure8, {"vehicle.guidance.figure8.turn_diameter_m=0"}), 2,
       "key 'vehicle.guidance.figure8.turn_diameter_m' = '0': must be > 0"},
      {check(kFigure8, {"vehicle.guidance.figure8.loop_angle_deg=180"}), 2,
       "key 'vehicle.guidance.figure8.loop_angle_deg' = '180': must be in [200, 360]"},
      // A turn too small to draw left waypoints on top of each other, and the message named the pattern's
      // section (vehicle.guidance.figure8) or a key that does not exist (vehicle.guidance.preview).
      // An anchor at the tow point: the starting arc had no plane, and the run diverged at t = 0.
      {check(std::string(TOWSIM_CONFIG_DIR) + "/oracles/catenary.yaml", {"end_body.fixed.position_m=[0, 0, 0]"}), 2,
       "key 'end_body.fixed.position_m' = '(sequence)': at the tow point (0 m from it): the starting arc needs the ends apart"},
      {check(kFigure8, {"vehicle.guidance.figure8.turn_diameter_m=1"}), 2,
       "key 'vehicle.guidance.figure8.turn_diameter_m' = '1': the turns are too small to draw with waypoints 10 m "
       "apart (waypoints 40 and 41 coincide)"},
      {check(kSurvey, {"vehicle.guidance.survey.min_turn_diameter_m=1e-7"}), 2,
       "key 'vehicle.guidance.survey.min_turn_diameter_m' = '1e-7': the turns are too small to draw with waypoints 50 m apart"},
      // A lane change a hair wider than the turn's diameter left a straight of a micrometre between its
      // arcs, whose waypoint coincided: refused, blamed on the turn diameter. The straight is dropped.
      {check(kSurvey, {"vehicle.guidance.survey.lane_spacing_m=250.000001"}), 0, "survey.yaml: ok ("},
  };
  towsim::test::expect_all(corpus);
}

TEST_CASE("hostile configurations: schedules out of range and parts that do not fit together", "[cli][hostile][config]") {
  const std::string rudder_mode = "vehicle.guidance.mode=rudder";
  const std::string table = "tow_point.motion=table";
  const std::vector<std::string> no_speed = {table, "tow_point.speed_kn=null", "tow_point.heading_deg=null",
                                             "tow_point.depth_m=null", "tow_point.turn=null", "initial.shape=straight"};
  auto with = [](std::vector<std::string> a, const std::string& b) {
    a.push_back(b);
    return a;
  };
  const std::vector<HostileCase> corpus = {
      // Ballast tank schedules
      {check(kCoupled, {"vehicle.tanks.0.schedule=[{start_s: 10, duration_s: 1e9, rate_m3_s: 0.01}]"}), 2,
       "tank 'bow': a command from 10 s for 1000000000 s ends after simulation.duration_s"},
      {check(kCoupled, {"vehicle.tanks.0.schedule=[{start_s: -1, duration_s: 5, rate_m3_s: 0.01}]"}), 2,
       "key 'vehicle.tanks.0.schedule.0.start_s' = '-1': must be >= 0"},
      {check(kCoupled, {"vehicle.tanks.0.schedule=[{start_s: 1, duration_s: 0, rate_m3_s: 0.01}]"}), 2,
       "key 'vehicle.tanks.0.schedule.0.duration_s' = '0': must be > 0"},
      {check(kCoupled, {"vehicle.tanks.0.schedule=[{start_s: 1, duration_s: 5, rate_m3_s: .nan}]"}), 2,
       "key 'vehicle.tanks.0.schedule.0.rate_m3_s' = '.nan': must be a number"},
      {check(kCoupled, {"vehicle.tanks.0.schedule=[{start_s: 1, duration_s: 5}]"}), 2,
       "key 'vehicle.tanks.0.schedule.0.rate_m3_s': required key is missing"},
      {check(kCoupled, {"vehicle.tanks.0.schedule={start_s: 1}"}), 2,
       "key 'vehicle.tanks.0.schedule' = '(mapping)': must be a non-empty list of mappings"},
      {check(kCoupled, {"vehicle.tanks=[{name: a, position_m: [0, 0, 0], capacity_m3: 1, fill: 0}, "
                        "{name: a, position_m: [0, 0, 0], capacity_m3: 1, fill: 0}]"}),
       2, "tank name 'a' is used twice"},
      // Rudder and heading schedules
      {check(kCoupled, {rudder_mode}), 2, "key 'vehicle.guidance.rudder': required key is missing"},
      {check(kCoupled, {rudder_mode, "vehicle.guidance.turn=null", "vehicle.guidance.rudder=[{time_s: 5, angle_deg: 1}, {time_s: 5, angle_deg: 2}]"}),
       2, "key 'vehicle.guidance.rudder.1.time_s' = '5': must be later than the command before it"},
      {check(kCoupled, {rudder_mode, "vehicle.guidance.turn=null", "vehicle.guidance.rudder=[{time_s: -5, angle_deg: 1}]"}), 2,
       "key 'vehicle.guidance.rudder.0.time_s' = '-5': must be >= 0"},
      {check(kCoupled, {rudder_mode, "vehicle.guidance.turn=null", "vehicle.guidance.rudder=[{time_s: 5, angle_deg: 1}]",
                        "vehicle.guidance.interpolation=cubic"}),
       2, "key 'vehicle.guidance.interpolation' = 'cubic': must be one of: hold, linear"},
      {check(kCoupled, {rudder_mode, "vehicle.guidance.turn=null", "vehicle.guidance.rudder=[{time_s: 5, angle_deg: 1}]",
                        "vehicle.surfaces.4.allocation.roll=1"}),
       2, "rudder mode needs a surface whose allocation is yaw alone"},
      {check(kCoupled, {"vehicle.guidance.schedule=[{time_s: 10, heading_deg: 5}]"}), 2, "a heading schedule and a turn exclude each other"},
      {check(kCoupled, {"vehicle.guidance.turn=null", "vehicle.guidance.schedule=[{time_s: 10, heading_deg: 5}, {time_s: 5, heading_deg: 6}]"}),
       2, "key 'vehicle.guidance.schedule.1.time_s' = '5': must be later than the set point before it"},
      {check(kCoupled, {"vehicle.guidance.turn=null", "vehicle.guidance.schedule=[{time_s: 10}]"}), 2,
       "key 'vehicle.guidance.schedule.0.heading_deg': required key is missing"},
      {check(kCoupled, {"vehicle.guidance.mode=steer"}), 2, "key 'vehicle.guidance.mode' = 'steer': must be one of: heading, rudder"},
      {check(kCoupled, {"vehicle.guidance.max_turn_rate_deg_s=2", "vehicle.guidance.min_turn_diameter_m=200"}), 2,
       "give at most one of max_turn_rate_deg_s and min_turn_diameter_m"},
      {check(kCoupled, {"vehicle.guidance.heading_gain_per_s=0"}), 2, "key 'vehicle.guidance.heading_gain_per_s' = '0': must be > 0"},
      {check(kCoupled, {"vehicle.guidance.turn.direction=left"}), 2, "key 'vehicle.guidance.turn.direction' = 'left': must be one of: starboard, port"},
      // Tow point tables
      {check(kPrescribed, {table}), 2, "key 'tow_point.speed_kn' = '10': unknown key under motion: table"},
      {check(kPrescribed, with(no_speed, "tow_point.table={time_s: [0, 100], position_m: [0, 0, 3, 1000, 0, 3]}")), 2,
       "the table must cover t = 0 to simulation.duration_s"},
      {check(kPrescribed, with(no_speed, "tow_point.table={time_s: [0, 400, 300], position_m: [0, 0, 3, 1000, 0, 3, 0, 0, 0]}")), 2,
       "key 'tow_point.table.time_s' = '(sequence)': times must increase strictly"},
      {check(kPrescribed, with(no_speed, "tow_point.table={time_s: [0, 400], position_m: [0, 0, 3, 1000, 0]}")), 2,
       "must hold 3 numbers (x, y, z) per time, flattened: expected 6, got 5"},
      {check(kPrescribed, with(no_speed, "tow_point.table={time_s: [0, 400], position_m: [0, 0, 3, 1000, 0, 3], velocity_m_s: [1, 2, 3]}")), 2,
       "key 'tow_point.table.velocity_m_s' = '(sequence)': must hold 3 numbers (x, y, z) per time, flattened: expected 6, got 3"},
      {check(kPrescribed, {table, "tow_point.speed_kn=null", "tow_point.heading_deg=null", "tow_point.depth_m=null", "tow_point.turn=null",
                           "tow_point.table={time_s: [0, 400], position_m: [0, 0, 3, 1000, 0, 3]}"}),
       2, "trim needs a straight or turn motion; with a table give initial.shape: straight"},
      {check(kPrescribed, {"tow_point.speed_kn=5", "tow_point.speed_m_s=2"}), 2, "give exactly one of speed_kn and speed_m_s"},
      {check(kPrescribed, {"tow_point.speed_kn=0"}), 2, "a turn needs a positive tow speed"},
      {check(kPrescribed, {"tow_point.motion=orbit"}), 2, "key 'tow_point.motion' = 'orbit': must be one of: straight, turn, table"},
      // Tow vehicle, ends and what hangs on the cable
      {check(kPrescribed, {"top_end.type=vehicle"}), 2, "key 'vehicle': required key is missing"},
      {check(kPrescribed, {"end_body.type=docked"}), 2, "'docked' carries the towfish on the tow vehicle: needs top_end.type: vehicle"},
      {check(kCoupled, {"top_end.type=ship"}), 2, "key 'top_end.type' = 'ship': must be one of: prescribed, vehicle, anchor"},
      {check(kCoupled, {"top_end.type=anchor"}), 2, "key 'top_end.position_m': required key is missing"},
      {check(kCoupled, {"vehicle=null"}), 2, "key 'vehicle': required key is missing"},
      {check(kCoupled, {"end_body.type=fixed", "end_body.fixed.position_m=[10, 0, 50]", "initial.shape=arc"}), 2,
       "a tow vehicle cannot tow an anchored cable"},
      {check(kCoupled, {"initial.shape=straight"}), 2, "a run with the tow vehicle starts from its trim: use 'trim'"},
      // Without its cable a towfish hung on nothing (0 links): with a shallow set point the run went ahead.
      {check(kCoupled, {"cable=null"}), 2, "key 'cable': required key is missing: the end body hangs on it"},
      {check(kCoupled, {"cable=null", "towfish.control.depth_setpoint_m=2"}), 2, "key 'cable': required key is missing"},
      // A level window shorter than the output interval held no sample: every level value NaN, status ok.
      {check(kCoupled, {"phases.level_window_s=0.05"}), 2,
       "key 'phases.level_window_s' = '0.05': is shorter than the output interval 1 / output.rate_hz = 0.1 s"},
      {check(kCoupled, {"vehicle.fuel=null"}), 2, "key 'vehicle.fuel': required key is missing"},
      {check(kCoupled, {"vehicle.surfaces.0.foil=nosuch"}), 2, "key 'vehicle.surfaces.0.foil' = 'nosuch': no foil 'nosuch' under vehicle.foils"},
      {check(kCoupled, {"vehicle.surfaces.1.name=bow_stbd"}), 2, "surface name 'bow_stbd' is used twice"},
      {check(kCoupled, {"vehicle.surfaces.0.normal=[0, 0, 2]"}), 2, "key 'vehicle.surfaces.0.normal' = '(sequence)': must be a unit vector"},
      {check(kCoupled, {"vehicle.surfaces.0.allocation.roll=-1e308"}), 2, "the allocation of the roll channel pushes the wrong way"},
      {check(kCoupled, {"vehicle.surfaces=[]"}), 2, "key 'vehicle.surfaces' = '(sequence)': must be a non-empty list of mappings"},
      {check(kCoupled, {"vehicle.propulsion.propeller.table={J: [0, 1], KT: [0.3, 0.1], KQ: [0.04, 0.02]}"}), 2,
       "give exactly one of wageningen_b and table"},
      {check(kCoupled, {"vehicle.propulsion.propeller.wageningen_b=null"}), 2, "give exactly one of wageningen_b and table"},
      {check(kCoupled, {"vehicle.propulsion.propeller.wageningen_b=null", "vehicle.propulsion.propeller.table={J: [0, 0], KT: [0.3, 0.1], KQ: [0.04, 0.02]}"}),
       2, "key 'vehicle.propulsion.propeller.table.J' = '(sequence)': must increase strictly"},
      {check(kCoupled, {"vehicle.propulsion.engine.power_curve.rpm=[800, 800, 1600, 2000, 2400, 2700, 2800]"}), 2,
       "key 'vehicle.propulsion.engine.power_curve.rpm' = '(sequence)': must increase strictly"},
      {check(kCoupled, {"vehicle.propulsion.engine.power_curve.rpm=[1, 2]"}), 2, "needs one power per rpm"},
      {check(kCoupled, {"vehicle.control.pitch_setpoint_deg=31"}), 2, "key 'vehicle.control.pitch_setpoint_deg' = '31': must be in [-30, 30]"},
      {check(kPrescribed, {"towfish.fins=[{name: a, position_m: [0, 0, 0], normal: [0, 1, 0]}]"}), 2,
       "at least 3 fins are needed for roll, pitch and yaw authority"},
      {check(kPrescribed, {"towfish.wing.normal=[1, 0, 0]"}), 2, "key 'towfish.wing.normal' = '(sequence)': must be a unit vector normal to the body x axis"},
      {check(kPrescribed, {"towfish.control.depth=null"}), 2, "key 'towfish.control.depth': required key is missing"},
      {check(kPrescribed, {"end_body.type=sphere"}), 2, "key 'end_body.sphere': required key is missing"},
      {check(kPrescribed, {"initial.shape=arc"}), 2, "'arc' is for a cable fixed at both ends"},
  };
  towsim::test::expect_all(corpus);
}

TEST_CASE("hostile configurations: waypoint lists and waypoint files that are not files", "[cli][hostile][config]") {
  towsim::test::TempDir d("waypoints");
  const std::string fifo = d / "fifo.csv";
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  {
    std::ofstream big(d / "big.csv");
    for (int i = 0; i < 400000; ++i) big << i << "," << i << "\n";  // 5.3 MB
  }
  const std::string turn = d.file("turn.csv", "x_m,y_m,turn\n0,0,0\n100,0,1e300\n200,0,0\n");
  const std::string words = d.file("words.csv", "x_m,y_m\n0,0\nfoo,bar\n");
  // A typo in the first row was taken for a header line and the row dropped; extra columns were ignored.
  const std::string typo = d.file("typo.csv", "1O0,0\n200,0\n300,0\n");
  const std::string extra = d.file("extra.csv", "0,0\n100,0,1,7\n");
  const std::string header_extra = d.file("hextra.csv", "x_m,y_m,turn\n0,0\n100,0,1,7\n");
  const std::string unknown = d.file("unknown.csv", "x_m,y_m,speed\n0,0,3\n100,0,3\n");
  const std::string no_y = d.file("noy.csv", "x_m,turn\n0,0\n100,1\n");
  const std::string twice = d.file("twice.csv", "x_m,y_m,x_m\n0,0,0\n100,0,0\n");
  const std::string hex = d.file("hex.csv", "0,0\n0x64,0\n");
  // A last empty cell was dropped (std::getline), so a trailing comma passed where an inner empty cell did
  // not; and t_s could be named twice.
  const std::string trailing = d.file("trailing.csv", "x_m,y_m,\n0,0,\n100,0,\n");
  const std::string row_trailing = d.file("rowtrailing.csv", "0,0\n100,0,\n");
  const std::string t_twice = d.file("ttwice.csv", "x_m,y_m,t_s,t_s\n0,0,0,0\n100,0,1,1\n");
  // A header past comment and blank lines, a UTF-8 byte order mark, blanks around cells (spreadsheets):
  // all were refused ("line 2: 'x_m' is not a decimal number", "header column '\xEF\xBB\xBFx_m'").
  const std::string friendly = d.file("friendly.csv", "\xEF\xBB\xBF# exported\n\n  # indented comment\n x_m , y_m\n0, 0\n100 ,\t0\n");
  const std::vector<std::string> mode = {"vehicle.guidance.mode=waypoints", "vehicle.guidance.turn=null"};
  auto file = [&](const std::string& path) {
    std::vector<std::string> s = mode;
    s.push_back("vehicle.guidance.waypoints_file=" + path);
    return check(kCoupled, s);
  };
  auto list = [&](const std::string& points) {
    std::vector<std::string> s = mode;
    s.push_back("vehicle.guidance.waypoints=" + points);
    return check(kCoupled, s);
  };
  const std::vector<HostileCase> corpus = {
      // /dev/zero and a FIFO never end (they hung); a directory read as an empty list.
      {file("/dev/zero"), 2, "key 'vehicle.guidance.waypoints_file' = '/dev/zero': /dev/zero: not a regular file"},
      {file(fifo), 2, fifo + ": not a regular file"},
      {file(d.path.string()), 2, d.path.string() + ": not a regular file"},
      {file(d / "big.csv"), 2, "waypoint files are limited to 4194304 bytes"},
      {file(d / "nowhere.csv"), 2, "nowhere.csv: cannot open the waypoint file (not found)"},
      {file(words), 2, "words.csv:3: expected x_m,y_m[,turn] numbers, got 'foo,bar'"},
      {file(typo), 2, "typo.csv:1: expected x_m,y_m[,turn] numbers, got '1O0,0' ('1O0' is not a decimal number)"},
      {file(extra), 2, "extra.csv:2: 4 values, expected x_m,y_m[,turn], got '100,0,1,7'"},
      {file(header_extra), 2, "hextra.csv:2: 2 values, expected 3 as the header names, got '0,0'"},
      {file(unknown), 2, "unknown.csv:1: header column 'speed' is not one of x_m, y_m, turn and t_s"},
      {file(no_y), 2, "noy.csv:1: the header names no y_m column, got 'x_m,turn'"},
      {file(twice), 2, "twice.csv:1: header column 'x_m' is given twice"},
      {file(trailing), 2, "trailing.csv:1: header column 3 is empty (a comma too many?); the columns are x_m, y_m, turn and t_s"},
      {file(row_trailing), 2, "rowtrailing.csv:2: expected x_m,y_m[,turn] numbers, got '100,0,' ('' is not a decimal number)"},
      {file(t_twice), 2, "ttwice.csv:1: header column 't_s' is given twice"},
      {file(hex), 2, "hex.csv:2: expected x_m,y_m[,turn] numbers, got '0x64,0' ('0x64' is not a decimal number)"},
      {file(friendly), 0, ": ok ("},
      // A turn number beyond an int was cast anyway (undefined behaviour).
      {file(turn), 2, "turn.csv:3: turn must be a whole number from 0 to 1000000, got '1e300'"},
      {list("[{x_m: 0, y_m: 0}]"), 2, "key 'vehicle.guidance.mode' = 'waypoints': waypoint mode needs at least two waypoints"},
      {list("[{x_m: 0, y_m: 0}, {x_m: 0, y_m: 0}]"), 2, "key 'vehicle.guidance.waypoints' = '(sequence)': waypoints 0 and 1 coincide"},
      {list("[{x_m: 0, y_m: 0}, {x_m: 10, y_m: 0, turn: -1}]"), 2, "key 'vehicle.guidance.waypoints.1.turn' = '-1': must be in [0, 1000000]"},
      {list("[{x_m: 0, y_m: 0}, {x_m: 10, y_m: 0, turn: 1.5}]"), 2, "key 'vehicle.guidance.waypoints.1.turn' = '1.5': must be an integer"},
      {list("[]"), 2, "key 'vehicle.guidance.waypoints' = '(sequence)': must be a non-empty list of mappings"},
      {check(kCoupled, mode), 2, "waypoint mode needs exactly one of waypoints and waypoints_file"},
      {list("[{x_m: 0, y_m: 0}, {x_m: 10, y_m: 0}]") + " --set vehicle.guidance.lookahead_m=0", 2,
       "key 'vehicle.guidance.lookahead_m' = '0': must be > 0"},
      {list("[{x_m: 0, y_m: 0}, {x_m: 10, y_m: 0}]") + " --set vehicle.guidance.acceptance_radius_m=-1", 2,
       "key 'vehicle.guidance.acceptance_radius_m' = '-1': must be >= 0"},
  };
  towsim::test::expect_all(corpus);
}
