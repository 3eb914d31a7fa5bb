// towsim command line: run, trim, check (and the study commands as they arrive).
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "towsim/config/error.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/io/run_output.hpp"
#include "towsim/run/run.hpp"
#include "towsim/study/executor.hpp"
#include "towsim/study/summaries.hpp"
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
  if (m.bottom.type == towsim::CableEnd::Type::towfish)
    for (std::size_t i = 0; i < s.deflections.size(); ++i)
      std::cout << (i ? ", " : "") << "\"" << m.bottom.towfish.surfaces[i].name
                << "\": " << json_number(s.deflections[i] * kRadToDeg);
  std::cout << "},\n";
  if (s.vehicle.present) {
    const towsim::VehicleTrim& v = s.vehicle;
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

int run_study_command(const std::string& file, std::string out, int jobs, const std::string& shard, bool list,
                      bool resume, bool fail_fast, bool quiet) {
  const towsim::study::StudyDef def = towsim::study::load_study(file);
  const towsim::study::CaseTable t = towsim::study::expand(def);
  if (list) {
    std::cout << "case";
    for (const auto& k : t.keys) std::cout << "," << k;
    std::cout << (t.role.empty() ? "" : ",role") << "\n";
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      std::cout << t.case_id[r];
      for (double v : t.rows[r]) std::cout << "," << json_number(v);
      if (!t.role.empty()) std::cout << "," << t.role[r];
      std::cout << "\n";
    }
    return 0;
  }
  towsim::study::ExecOptions o;
  o.output = out.empty() ? "results/" + def.name + ".h5" : out;
  o.jobs = jobs;
  o.resume = resume;
  o.fail_fast = fail_fast;
  o.progress = !quiet;
  if (std::sscanf(shard.c_str(), "%d/%d", &o.shard, &o.shards) != 2 || o.shards < 1 || o.shard < 1 || o.shard > o.shards)
    throw std::runtime_error("--shard wants K/N with 1 <= K <= N, got '" + shard + "'");
  if (const auto dir = std::filesystem::path(o.output).parent_path(); !dir.empty()) std::filesystem::create_directories(dir);
  const towsim::study::ExecReport r = towsim::study::run_study(def, o);
  std::cout << def.name << ": " << r.cases << " cases (" << r.skipped << " already done, " << r.ran << " run, " << r.failed
            << " failed) in " << r.wall_seconds << " s wall; " << r.case_seconds << " s of simulation\n";
  if (r.complete) std::cout << "wrote " << o.output << "\n";
  return r.failed > 0 && fail_fast ? 5 : 0;
}

int envelope_command(const std::string& file, const std::string& x, const std::string& y, const std::string& z,
                     const std::string& reduce, const std::string& out, const std::string& png) {
  const auto r = towsim::study::read_study_results(file);
  const auto e = towsim::study::envelope(r, x, y, z, reduce);
  std::string csv_path = out;
  if (out.empty()) {
    towsim::study::write_envelope_csv(e, std::cout);
    if (png.empty()) return 0;
    csv_path = png + ".csv";
  }
  {
    std::ofstream os(csv_path);
    if (!os) throw std::runtime_error("cannot write " + csv_path);
    towsim::study::write_envelope_csv(e, os);
  }
  if (!png.empty()) {
    const std::string script = std::string(TOWSIM_SOURCE_DIR) + "/postprocess/heatmap.py";
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + csv_path + "' '" + png + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("heat map failed: " + cmd);
    std::cout << "wrote " << png << "\n";
  }
  return 0;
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

  auto* study = app.add_subcommand("study", "Run a study: expand its cases and run them on all cores");
  std::string study_file, shard = "1/1";
  int jobs = 0;
  bool list = false, resume = false, fail_fast = false, quiet = false;
  study->add_option("study", study_file, "Study definition (YAML)")->required()->check(CLI::ExistingFile);
  study->add_option("-j,--jobs", jobs, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  study->add_option("-o,--output", out, "Study HDF5 file (default results/<study name>.h5)");
  study->add_option("--shard", shard, "Run slice K of N (K/N, 1-based) for job arrays; join with 'towsim merge'");
  study->add_flag("--list", list, "Print the case table and exit");
  study->add_flag("--resume", resume, "Keep the cases an interrupted run finished; run the rest");
  study->add_flag("--fail-fast", fail_fast, "Stop at the first failed case");
  study->add_flag("-q,--quiet", quiet, "No progress output");

  auto* merge = app.add_subcommand("merge", "Join the shard outputs of one study into one file");
  std::vector<std::string> shard_files;
  merge->add_option("output", out, "Merged study HDF5 file")->required();
  merge->add_option("shards", shard_files, "Shard output files (their .d case directories must exist)")->required();

  auto* table = app.add_subcommand("table", "Print the Table 1 style summary of a study file");
  std::string study_h5;
  bool csv = false, stats = false;
  std::vector<std::string> thresholds;
  table->add_option("file", study_h5, "Study HDF5 file")->required()->check(CLI::ExistingFile);
  table->add_flag("--csv", csv, "Comma-separated values, full precision");
  table->add_flag("--stats", stats, "Percentiles and exceedance over the cases (Monte Carlo studies)");
  table->add_option("--exceed", thresholds, "With --stats: QUANTITY=VALUE, print P(quantity > value)");

  auto* env = app.add_subcommand("envelope", "Map a quantity over two factors (CSV, and a PNG heat map)");
  std::string ex, ey, ez, reduce = "max", png;
  env->add_option("file", study_h5, "Study HDF5 file")->required()->check(CLI::ExistingFile);
  env->add_option("--x", ex, "Factor key on the x axis")->required();
  env->add_option("--y", ey, "Factor key on the y axis")->required();
  env->add_option("--z", ez, "Quantity (e.g. tension_top_turn_max, speed_turn_min, roll_turn_max_abs)")->required();
  env->add_option("--reduce", reduce, "max or min over the other factors at each cell");
  env->add_option("-o,--output", out, "CSV file (default: standard output)");
  env->add_option("--png", png, "Also draw a heat map (Debian python3-matplotlib)");

  auto* sob = app.add_subcommand("sobol", "First-order and total Sobol indices of a Saltelli study");
  std::size_t bootstrap = 1000;
  sob->add_option("file", study_h5, "Study HDF5 file")->required()->check(CLI::ExistingFile);
  sob->add_option("--z", ez, "Quantity")->required();
  sob->add_option("--bootstrap", bootstrap, "Bootstrap resamples for the 95 % intervals");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*study) return run_study_command(study_file, out, jobs, shard, list, resume, fail_fast, quiet);
    if (*merge) {
      towsim::study::merge_shards(shard_files, out);
      std::cout << "merged " << shard_files.size() << " shards into " << out << "\n";
      return 0;
    }
    if (*table) {
      const auto r = towsim::study::read_study_results(study_h5);
      if (stats) {
        std::vector<std::pair<std::string, double>> th;
        for (const auto& t : thresholds) {
          const auto eq = t.find('=');
          if (eq == std::string::npos) throw std::runtime_error("--exceed wants QUANTITY=VALUE, got '" + t + "'");
          th.emplace_back(t.substr(0, eq), std::stod(t.substr(eq + 1)));
        }
        towsim::study::print_statistics(r, th, std::cout);
      } else {
        towsim::study::print_table(r, csv, std::cout);
      }
      return 0;
    }
    if (*env) return envelope_command(study_h5, ex, ey, ez, reduce, out, png);
    if (*sob) {
      const auto r = towsim::study::read_study_results(study_h5);
      const auto idx = towsim::study::study_sobol(r, ez, bootstrap);
      std::printf("Sobol indices of %s over %zu base samples (%zu bootstrap resamples, %.0f %% intervals)\n", ez.c_str(),
                  idx.n, idx.bootstrap, idx.level * 100);
      std::printf("%-40s %8s %20s %8s %20s\n", "factor", "S1", "interval", "ST", "interval");
      for (const auto& f : idx.factors)
        std::printf("%-40s %8.4f [%8.4f, %8.4f] %8.4f [%8.4f, %8.4f]\n", f.key.c_str(), f.first, f.first_ci.lo,
                    f.first_ci.hi, f.total, f.total_ci.lo, f.total_ci.hi);
      return 0;
    }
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
        if (s.vehicle.present) {
          const towsim::VehicleTrim& v = s.vehicle;
          std::cout << "vehicle: " << v.speed << " m/s (" << v.speed * 3600.0 / 1852.0 << " kn), depth " << v.depth
                    << " m, pitch " << v.pitch * kRadToDeg << " deg, " << v.engine_rpm << " rpm, rack " << v.rack
                    << ", power " << v.power / 1e3 << " kW, thrust " << v.thrust << " N, tow tension "
                    << v.tow_tension << " N" << (v.power_limited ? ", POWER LIMITED" : "") << "\n  planes/rudder [deg]:";
          for (std::size_t i = 0; i < v.deflections.size(); ++i)
            std::cout << " " << model.top.vehicle.surfaces[i].name << " " << v.deflections[i] * kRadToDeg;
          std::cout << "\n";
        }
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
