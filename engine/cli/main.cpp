// towsim command line: run, trim, check (and the study commands as they arrive).
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "towsim/config/error.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/io/run_output.hpp"
#include "towsim/run/run.hpp"
#include "towsim/trim/trim.hpp"

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

void print_trim_json(const towsim::Model& m, const towsim::SteadyState& s) {
  std::cout << "{\n  \"model\": \"" << m.name << "\",\n"
            << "  \"tension_top_N\": " << json_number(s.tension_top) << ",\n"
            << "  \"tension_bottom_N\": " << json_number(s.tension_bottom) << ",\n"
            << "  \"towfish_depth_m\": " << json_number(s.depth) << ",\n"
            << "  \"layback_m\": " << json_number(s.layback) << ",\n"
            << "  \"cable_top_angle_deg\": " << json_number(s.top_angle * kRadToDeg) << ",\n"
            << "  \"towfish_pitch_deg\": " << json_number(s.pitch * kRadToDeg) << ",\n"
            << "  \"deflections_deg\": {";
  if (m.end.type == towsim::EndBody::Type::towfish)
    for (std::size_t i = 0; i < s.deflections.size(); ++i)
      std::cout << (i ? ", " : "") << "\"" << m.end.towfish.surfaces[i].name
                << "\": " << json_number(s.deflections[i] * kRadToDeg);
  std::cout << "},\n  \"warning\": \"" << s.warning << "\"\n}\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"towsim: coupled tow vehicle, cable and towfish simulation"};
  app.require_subcommand(1);
  std::string config, out;
  std::vector<std::string> sets;

  auto* run = app.add_subcommand("run", "Simulate one configuration and write its time histories to HDF5");
  run->add_option("config", config, "Run configuration (YAML)")->required()->check(CLI::ExistingFile);
  run->add_option("--set", sets, "Override a configuration key: key.path=value (repeatable)");
  run->add_option("-o,--output", out, "Output HDF5 file (default results/<config name>.h5)");

  auto* trim = app.add_subcommand("trim", "Compute the steady straight-tow state");
  trim->add_option("config", config, "Run configuration (YAML)")->required()->check(CLI::ExistingFile);
  trim->add_option("--set", sets, "Override a configuration key: key.path=value (repeatable)");
  bool json = false;
  trim->add_flag("--json", json, "Print the steady state as JSON");

  auto* check = app.add_subcommand("check", "Validate a configuration and exit");
  check->add_option("config", config, "Run configuration (YAML)")->required()->check(CLI::ExistingFile);
  check->add_option("--set", sets, "Override a configuration key: key.path=value (repeatable)");

  CLI11_PARSE(app, argc, argv);
  try {
    const towsim::Model model = towsim::config::load_model_file(config, sets);
    if (*check) {
      std::cout << config << ": ok (" << model.cable.links() << " links, state size " << model.layout.size << ")\n";
      return 0;
    }
    if (*trim) {
      const towsim::SteadyState s = towsim::trim(model);
      if (json) {
        print_trim_json(model, s);
      } else {
        std::cout << "top tension " << s.tension_top << " N, bottom tension " << s.tension_bottom << " N, depth "
                  << s.depth << " m, layback " << s.layback << " m, top angle " << s.top_angle * kRadToDeg
                  << " deg\n";
        if (!s.warning.empty()) std::cout << "warning: " << s.warning << "\n";
      }
      return 0;
    }
    // run
    if (out.empty()) out = "results/" + std::filesystem::path(config).stem().string() + ".h5";
    if (const auto dir = std::filesystem::path(out).parent_path(); !dir.empty()) std::filesystem::create_directories(dir);
    const Eigen::VectorXd x0 = towsim::initial_state(model);
    const towsim::RunResult r = towsim::run_simulation(model, x0);
    towsim::io::write_run(out, model, r);
    const double simulated = r.status.code == towsim::RunStatus::Code::ok ? model.sim.duration : r.status.time;
    std::cout << model.name << ": " << r.status.str() << "; " << simulated << " s simulated in "
              << r.wall_seconds << " s wall (" << simulated / r.wall_seconds << "x real time), "
              << r.steps << " steps; max link drift " << r.max_drift << "\n"
              << "wrote " << out << "\n";
    return r.status.code == towsim::RunStatus::Code::ok ? 0 : 3;
  } catch (const towsim::config::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const towsim::TrimError& e) {
    std::cerr << config << ": trim failed: " << e.what() << "\n";
    return 4;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
