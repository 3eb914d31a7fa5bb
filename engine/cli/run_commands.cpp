// towsim run, trim and check.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "common.hpp"
#include "towsim/io/output_lock.hpp"
#include "towsim/config/estimate.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/run/summary.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/run_output.hpp"
#include "towsim/model/number_text.hpp"
#include "towsim/run/run.hpp"
#include "towsim/run/stability.hpp"
#include "towsim/trim/at_rest.hpp"
#include "towsim/trim/trim.hpp"

namespace towsim::cli {

namespace {

// towsim run's output: written under a temporary name, reopened and checked, then renamed into place,
// so that a full disk never leaves an unreadable file at the final path.
void write_run_checked(const std::string& out, const Model& model, const RunResult& r, const std::string& command) {
  const std::string tmp = out + "." + std::to_string(getpid()) + ".tmp";
  try {
    io::write_run(tmp, model, r, command);
    const auto back = io::H5File::open_read(tmp);
    if (back.read_doubles("/history/time").size() != r.history.samples())
      throw io::WriteError("'" + tmp + "' does not read back after writing");
  } catch (const io::WriteError&) {
    remove_quietly(tmp);
    throw;
  } catch (const std::exception& e) {
    remove_quietly(tmp);
    throw io::WriteError("cannot write '" + out + "': " + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out, ec);
  if (ec) {
    remove_quietly(tmp);
    throw io::WriteError("cannot rename '" + tmp + "' to '" + out + "': " + ec.message());
  }
}

void print_trim_json(const Model& m, const SteadyState& s) {
  std::cout << "{\n  \"model\": \"" << m.name << "\",\n"
            << "  \"tension_top_N\": " << json_number(s.tension_top) << ",\n"
            << "  \"tension_bottom_N\": " << json_number(s.tension_bottom) << ",\n"
            << "  \"towfish_depth_m\": " << json_number(s.depth) << ",\n"
            << "  \"layback_m\": " << json_number(s.layback) << ",\n"
            << "  \"cable_top_angle_deg\": " << json_number(s.top_angle * kRadToDeg) << ",\n"
            << "  \"towfish_pitch_deg\": " << json_number(s.pitch * kRadToDeg) << ",\n"
            << "  \"deflections_deg\": {";
  if (m.bottom.type == CableEnd::Type::towfish)
    for (std::size_t i = 0; i < s.deflections.size(); ++i)
      std::cout << (i ? ", " : "") << "\"" << m.bottom.towfish.surfaces[i].name
                << "\": " << json_number(s.deflections[i] * kRadToDeg);
  std::cout << "},\n";
  if (s.vehicle.present) {
    const VehicleTrim& v = s.vehicle;
    std::cout << "  \"vehicle\": {\"speed_m_s\": " << json_number(v.speed) << ", \"speed_kn\": "
              << json_number(v.speed * 3600.0 / 1852.0) << ", \"depth_m\": " << json_number(v.depth)
              << ", \"pitch_deg\": " << json_number(v.pitch * kRadToDeg) << ", \"engine_rpm\": "
              << json_number(v.engine_rpm) << ", \"rack\": " << json_number(v.rack) << ", \"power_kW\": "
              << json_number(v.power / 1e3) << ", \"thrust_N\": " << json_number(v.thrust)
              << ", \"tow_tension_N\": " << json_number(v.tow_tension) << ", \"power_limited\": "
              << (v.power_limited ? "true" : "false") << ",\n    \"deflections_deg\": {";
    for (std::size_t i = 0; i < v.deflections.size(); ++i)
      std::cout << (i ? ", " : "") << "\"" << m.top.vehicle.surfaces[i].name
                << "\": " << json_number(v.deflections[i] * kRadToDeg);
    std::cout << "}},\n";
  }
  std::cout << "  \"warning\": \"" << s.warning << "\"\n}\n";
}

void print_trim(const Model& model, const SteadyState& s) {
  std::cout << "top tension " << s.tension_top << " N, bottom tension " << s.tension_bottom << " N, depth " << s.depth
            << " m, layback " << s.layback << " m, top angle " << s.top_angle * kRadToDeg << " deg\n";
  if (s.vehicle.present) {
    const VehicleTrim& v = s.vehicle;
    std::cout << "vehicle: " << v.speed << " m/s (" << v.speed * 3600.0 / 1852.0 << " kn), depth " << v.depth
              << " m, pitch " << v.pitch * kRadToDeg << " deg, " << v.engine_rpm << " rpm, rack " << v.rack
              << ", power " << v.power / 1e3 << " kW, thrust " << v.thrust << " N, tow tension " << v.tow_tension
              << " N" << (v.power_limited ? ", POWER LIMITED" : "") << "\n  planes/rudder [deg]:";
    for (std::size_t i = 0; i < v.deflections.size(); ++i)
      std::cout << " " << model.top.vehicle.surfaces[i].name << " " << v.deflections[i] * kRadToDeg;
    std::cout << "\n";
  }
  if (!s.warning.empty()) std::cout << "warning: " << s.warning << "\n";
}

}  // namespace

int check_command(const RunArgs& a) {
  const config::Source source = config::Source::from_file(a.config);
  switch (definition_kind(source.root())) {
    case DefinitionKind::study: return check_study_command(a.config, a.sets, a.allow_large);
    case DefinitionKind::calibration: return check_calibration_command(a.config, a.sets, a.allow_large);
    case DefinitionKind::configuration:
    case DefinitionKind::unknown: break;
  }
  const Model model = load_configuration(a.config, a.sets.empty() ? source : source.with_overrides(a.sets));
  config::RunEstimate est = config::estimate_run(model);
  if (!a.allow_large) config::check_run_limits(est, {}, a.config);
  // An unstable trim holds esdirk3's steps (run/stability.hpp): the estimate counts them, and the user
  // hears of the mode before a long run rather than after it.
  std::string stability;
  if (stability_applies(model)) {
    try {
      const StabilityReport rep = linear_stability(model, 0.0, initial_state(model));
      if (!rep.unstable.empty()) {
        stability = "initial state: " + rep.text();
        if (model.sim.method == Simulation::Method::esdirk3 && model.sim.resolve_unstable_modes) {
          const double h = rep.step_bound(model.sim.max_step);
          const double held = model.sim.duration / h;
          if (held > est.steps) {
            est.seconds *= held / est.steps;
            est.steps = held;
          }
          stability += "; esdirk3's steps held at or below " + number_text(h) + " s to resolve it";
        }
      }
    } catch (const TrimError& e) {
      stability = std::string("initial state: not analysed (the trim failed: ") + e.what() + ")";
    }
  }
  if (!a.allow_large) config::check_run_limits(est, {}, a.config);
  if (!stability.empty()) std::cout << stability << "\n";
  if (const std::string late = turn_after_end(model); !late.empty()) std::cout << "warning: " << late << "\n";
  if (model.top.type == CableEnd::Type::vehicle) {
    const AtRestReport rest = at_rest_report(model);
    std::cout << rest.text() << "\n";
    if (!rest.warning().empty()) std::cout << "warning: " << rest.warning() << "\n";
  }
  std::cout << a.config << ": ok (" << model.cable.links() << " links, state size " << model.layout.size
            << "; estimate " << est.str() << ")\n";
  return kOk;
}

int trim_command(const RunArgs& a) {
  const Model model = load_configuration(a.config, configuration_source(a.config, a.sets));
  const SteadyState s = trim(model);
  if (a.json) print_trim_json(model, s);
  else print_trim(model, s);
  return kOk;
}

int run_command(const RunArgs& a) {
  if (a.out_given) check_output(a.out, "-o");
  if (a.out_given) check_not_input(a.out, "-o", {a.config});
  const Model model = load_configuration(a.config, configuration_source(a.config, a.sets));
  if (!a.allow_large) config::check_run_limits(config::estimate_run(model), {}, a.config);
  // The default output is results/STEM-run.h5, not results/STEM.h5, which is also the name of a study's file
  // (configs/default.yaml and studies/default.yaml both wrote results/default.h5, each over the other).
  const std::string out =
      a.out_given ? a.out : "results/" + std::filesystem::path(a.config).stem().string() + "-run.h5";
  refuse_to_replace_other(out, false);
  make_parent(out);
  std::string command = "towsim run " + a.config;
  for (const auto& s : a.sets) command += " --set " + s;
  if (a.out_given) command += " -o " + a.out;  // (the file's `history` says how it was made, as given)
  // One writer per output, as for studies: a study or another run writing `out` holds it (exit 8).
  const io::OutputLock lock = io::OutputLock::acquire(out, command);
  std::string trim_warning;  // (a set point that a loop with integral action cannot hold in the trim)
  const Eigen::VectorXd x0 = initial_state(model, &trim_warning);
  RunOptions options;
  options.threads = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const RunResult r = run_simulation(model, x0, options);
  write_run_checked(out, model, r, command);
  const bool ok = r.status.code == RunStatus::Code::ok;
  const double simulated = ok ? model.sim.duration : r.status.time;
  // A run that did not end ok gives no speed figure: its wall time covers only what it simulated, up to
  // where it went wrong (the same rule as the benchmarks').
  std::ostringstream speed;
  if (ok) speed << simulated / r.wall_seconds << "x real time";
  else speed << "no speed figure: the run did not end ok";
  std::cout << model.name << ": " << r.status.str() << "; " << simulated << " s simulated in " << r.wall_seconds
            << " s wall (" << speed.str() << "), " << r.steps << " steps ("
            << r.stats.rejected << " rejected, " << r.stats.newton_failures << " Newton failure"
            << (r.stats.newton_failures == 1 ? "" : "s") << ", h " << r.stats.min_step
            << " .. " << r.stats.max_step << " s); max link drift " << r.max_drift << "\n";
  if (!r.stability.unstable.empty()) {
    std::cout << "initial state: " << r.stability.text();
    if (model.sim.method == Simulation::Method::esdirk3)
      std::cout << (model.sim.resolve_unstable_modes ? "; steps held at or below " + number_text(r.stability_step_bound) + " s to resolve it"
                                                     : std::string("; not resolved (simulation.resolve_unstable_modes: false)"));
    std::cout << "\n";
  }
  // A rigid link in compression: where a real cable would go slack, the model is outside its validity.
  // (The summary's extrema of the channel: min and the time of it.)
  const auto& channels = summary_channels();
  const std::size_t k = static_cast<std::size_t>(
      std::find_if(channels.begin(), channels.end(), [](const Quantity& q) { return q.name == "tension_link_min"; }) - channels.begin());
  if (const CaseSummary sum = summarize(model, r); k < channels.size() && sum.extrema[4 * k] < 0.0)
    std::cout << "warning: the cable went into compression (smallest link tension " << number_text(sum.extrema[4 * k])
              << " N at t = " << number_text(sum.extrema[4 * k + 1]) << " s): a real cable goes slack there, which the rigid links do not model\n";
  if (!trim_warning.empty()) std::cout << "warning: the trim it started from misses a set point: " << trim_warning << "\n";
  // (a run that failed before the end says why; that it would not have turned either is noise then)
  if (const std::string late = turn_after_end(model); ok && !late.empty()) std::cout << "warning: " << late << "\n";
  std::cout << "wrote " << out << "\n";
  return r.status.code == RunStatus::Code::ok ? kOk : kDiverged;
}

}  // namespace towsim::cli
