// towsim command line: run, trim, check (and the study commands as they arrive).
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <new>
#include <regex>

#include "towsim/config/error.hpp"
#include "towsim/config/estimate.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/output_lock.hpp"
#include "towsim/config/load_model.hpp"
#include "towsim/io/run_output.hpp"
#include "towsim/run/run.hpp"
#include "towsim/study/executor.hpp"
#include "towsim/study/summaries.hpp"
#include "towsim/trim/trim.hpp"

namespace {

// Exit codes (docs/exit-codes.md; tests/test_exit_codes.cpp runs each one).
enum Exit : int {
  kOk = 0,
  kError = 1,      // anything else: an unreadable input HDF5 file, a failed heat map, out of memory
  kInput = 2,      // bad command line, configuration or study file (every problem listed)
  kDiverged = 3,   // towsim run: the run diverged or lost control (what was computed is written)
  kNoTrim = 4,     // towsim trim / run: no steady tow (the depth set point cannot be reached)
  kFailFast = 5,   // towsim study --fail-fast stopped at a failed case
  kWrite = 6,      // an output could not be written (disk full, file size limit, I/O error, permission)
  kTooLarge = 7,   // refused: the estimated run or study is beyond the limits (--allow-large)
  kLocked = 8,     // the output is being written by another towsim process
};

// A command-line value that is wrong: exit 2 with the message.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A whole number from a command-line value, or a UsageError naming the option and the range.
long long parse_count(const std::string& text, long long lo, long long hi, const std::string& option) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < lo || v > hi || text.find_first_of(" \t") != std::string::npos)
    throw UsageError(option + " wants a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                     ", got '" + text + "'");
  return v;
}

// CLI11 check for a count: a message in the option's own terms instead of CLI11's range text.
CLI::Validator count_check(long long lo, long long hi, const std::string& what) {
  return CLI::Validator(
      [lo, hi, what](std::string& v) -> std::string {
        try {
          (void)parse_count(v, lo, hi, what);
        } catch (const UsageError&) {  // (CLI11 puts the option's name in front)
          return "wants a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" + v + "'";
        }
        return "";
      },
      "INT in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

// An output file name given with -o: not empty, not a directory.
void check_output(const std::string& path, const std::string& option) {
  if (path.empty()) throw UsageError(option + ": the output file name is empty");
  if (path.back() == '/' || std::filesystem::is_directory(path))
    throw UsageError(option + ": '" + path + "' is a directory; give a file name");
}

void make_parent(const std::string& path) {
  std::error_code ec;
  if (const auto dir = std::filesystem::path(path).parent_path(); !dir.empty()) {
    std::filesystem::create_directories(dir, ec);
    if (ec) throw towsim::io::WriteError("cannot create the folder " + dir.string() + ": " + ec.message());
  }
}

void remove_quietly(const std::string& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

// towsim run's output: written under a temporary name, reopened and checked, then renamed into place,
// so that a full disk never leaves an unreadable file at the final path.
void write_run_checked(const std::string& out, const towsim::Model& model, const towsim::RunResult& r) {
  const std::string tmp = out + "." + std::to_string(getpid()) + ".tmp";
  try {
    towsim::io::write_run(tmp, model, r);
    const auto back = towsim::io::H5File::open_read(tmp);
    if (back.read_doubles("/time").size() != r.history.samples())
      throw towsim::io::WriteError("'" + tmp + "' does not read back after writing");
  } catch (const towsim::io::WriteError&) {
    remove_quietly(tmp);
    throw;
  } catch (const std::exception& e) {
    remove_quietly(tmp);
    throw towsim::io::WriteError("cannot write '" + out + "': " + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out, ec);
  if (ec) {
    remove_quietly(tmp);
    throw towsim::io::WriteError("cannot rename '" + tmp + "' to '" + out + "': " + ec.message());
  }
}

// --shard K/N, strictly: two whole numbers, 1 <= K <= N.
std::pair<int, int> parse_shard(const std::string& shard) {
  static const std::regex re("([0-9]{1,7})/([0-9]{1,7})");
  std::smatch m;
  int k = 0, n = 0;
  if (std::regex_match(shard, m, re)) {
    k = std::stoi(m[1]);
    n = std::stoi(m[2]);
  }
  if (k < 1 || n < 1 || k > n)
    throw UsageError("--shard wants K/N with whole numbers 1 <= K <= N (e.g. 2/8), got '" + shard + "'");
  return {k, n};
}

// --exceed QUANTITY=VALUE
std::pair<std::string, double> parse_threshold(const std::string& t) {
  const auto eq = t.find('=');
  double v = 0.0;
  bool good = eq != std::string::npos && eq > 0 && eq + 1 < t.size();
  if (good) {
    const std::string num = t.substr(eq + 1);
    errno = 0;
    char* end = nullptr;
    v = std::strtod(num.c_str(), &end);
    good = *end == '\0' && errno != ERANGE && std::isfinite(v);
  }
  if (!good) throw UsageError("--exceed wants QUANTITY=VALUE with a finite number VALUE, got '" + t + "'");
  return {t.substr(0, eq), v};
}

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

int run_study_command(const std::string& file, const std::string& out, int jobs, const std::string& shard, bool list,
                      bool resume, bool fail_fast, bool quiet, bool allow_large, bool out_given) {
  const towsim::study::StudyDef def = towsim::study::load_study(file);
  const auto [k, n] = parse_shard(shard);
  if (out_given) check_output(out, "-o");
  towsim::study::CaseTable t;
  try {
    t = towsim::study::expand(def);
  } catch (const std::invalid_argument& e) {  // a design that cannot be built (e.g. unequal list levels)
    throw towsim::config::ConfigError({{file, 0, "factors", "", e.what()}});
  }
  if (list) {
    std::cout << "case";
    for (const auto& key : t.keys) std::cout << "," << key;
    std::cout << (t.role.empty() ? "" : ",role") << "\n";
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      std::cout << t.case_id[r];
      for (double v : t.rows[r]) std::cout << "," << json_number(v);
      if (!t.role.empty()) std::cout << "," << t.role[r];
      std::cout << "\n";
    }
    return kOk;
  }
  towsim::study::ExecOptions o;
  o.output = out_given ? out : "results/" + def.name + ".h5";
  o.jobs = jobs;
  o.resume = resume;
  o.fail_fast = fail_fast;
  o.progress = !quiet;
  o.allow_large = allow_large;
  o.shard = k;
  o.shards = n;
  o.command = "towsim study " + file;
  // The study's size before it starts: refused beyond the limits, and announced when it is long.
  const towsim::study::StudyEstimate est = towsim::study::estimate_study(def, t, k, n);
  if (!allow_large) towsim::study::check_study_limits(est, {}, jobs);
  if (est.wall_seconds(jobs) > 60.0) std::cerr << def.name << ": estimate " << est.str(jobs) << "\n";
  make_parent(o.output);
  const towsim::study::ExecReport r = towsim::study::run_study(def, o);
  const auto list_ids = [](const std::vector<std::uint64_t>& ids) {
    std::string s;
    for (std::size_t i = 0; i < ids.size() && i < 20; ++i) s += (i ? ", " : "") + std::to_string(ids[i]);
    return s + (ids.size() > 20 ? ", ..." : "");
  };
  if (!r.stale.empty())
    std::cerr << "resume: " << r.stale.size() << " finished case" << (r.stale.size() == 1 ? " was" : "s were")
              << " made by a different configuration (the study, its base or the program changed) and ran again: "
              << list_ids(r.stale) << "\n";
  if (!r.invalid.empty())
    std::cerr << "resume: " << r.invalid.size() << " case file" << (r.invalid.size() == 1 ? " was" : "s were")
              << " unreadable or incomplete and ran again: " << list_ids(r.invalid) << " (" << r.invalid_reasons[0]
              << ")\n";
  std::cout << def.name << ": " << r.cases << " cases (" << r.skipped << " already done, " << r.ran << " run, " << r.failed
            << " failed) in " << r.wall_seconds << " s wall; " << r.case_seconds << " s of simulation\n";
  if (r.complete) std::cout << "wrote " << o.output << "\n";
  else if (fail_fast && r.failed > 0)
    std::cout << "stopped at the first failed case (--fail-fast); --resume runs the rest\n";
  return r.failed > 0 && fail_fast ? kFailFast : kOk;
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
  bool allow_large = false;
  const std::string large_help = "Run even when the estimated size is beyond the limits (docs/exit-codes.md)";

  auto* run = app.add_subcommand("run", "Simulate one configuration and write its time histories to HDF5");
  run->add_option("config", config, "Run configuration (YAML)")->required()->check(CLI::ExistingFile);
  run->add_option("--set", sets, "Override a configuration key: key.path=value (repeatable)");
  auto* run_out = run->add_option("-o,--output", out, "Output HDF5 file (default results/<config name>.h5)");
  run->add_flag("--allow-large", allow_large, large_help);

  auto* trim = app.add_subcommand("trim", "Compute the steady straight-tow state");
  trim->add_option("config", config, "Run configuration (YAML)")->required()->check(CLI::ExistingFile);
  trim->add_option("--set", sets, "Override a configuration key: key.path=value (repeatable)");
  bool json = false;
  trim->add_flag("--json", json, "Print the steady state as JSON");

  auto* check = app.add_subcommand("check", "Validate a configuration and its estimated size, and exit");
  check->add_option("config", config, "Run configuration (YAML)")->required()->check(CLI::ExistingFile);
  check->add_option("--set", sets, "Override a configuration key: key.path=value (repeatable)");
  check->add_flag("--allow-large", allow_large, large_help);

  auto* study = app.add_subcommand("study", "Run a study: expand its cases and run them on all cores");
  std::string study_file, shard = "1/1";
  int jobs = 0;
  bool list = false, resume = false, fail_fast = false, quiet = false;
  study->add_option("study", study_file, "Study definition (YAML)")->required()->check(CLI::ExistingFile);
  study->add_option("-j,--jobs", jobs, "Worker threads (default 0: all cores)")->check(count_check(0, 1024, "-j"));
  auto* study_out = study->add_option("-o,--output", out, "Study HDF5 file (default results/<study name>.h5)");
  study->add_option("--shard", shard, "Run slice K of N (K/N, 1-based) for job arrays; join with 'towsim merge'");
  study->add_flag("--list", list, "Print the case table and exit");
  study->add_flag("--resume", resume, "Keep the cases an interrupted run finished (same configuration); run the rest");
  study->add_flag("--fail-fast", fail_fast, "Stop at the first failed case");
  study->add_flag("-q,--quiet", quiet, "No progress output");
  study->add_flag("--allow-large", allow_large, large_help);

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
  auto* env_out = env->add_option("-o,--output", out, "CSV file (default: standard output)");
  env->add_option("--png", png, "Also draw a heat map (Debian python3-matplotlib)");

  auto* sob = app.add_subcommand("sobol", "First-order and total Sobol indices of a Saltelli study");
  long long bootstrap = 1000;
  sob->add_option("file", study_h5, "Study HDF5 file")->required()->check(CLI::ExistingFile);
  sob->add_option("--z", ez, "Quantity")->required();
  sob->add_option("--bootstrap", bootstrap, "Bootstrap resamples for the 95 % intervals (0 to 100000)")
      ->check(count_check(0, 100000, "--bootstrap"));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Every command-line mistake is exit 2 (CLI11's own codes are not used).
    std::cerr << "error: " << e.what() << "\nrun 'towsim --help' or 'towsim COMMAND --help' for the options\n";
    return kInput;
  }
  try {
    if (*study)
      return run_study_command(study_file, out, jobs, shard, list, resume, fail_fast, quiet, allow_large,
                               study_out->count() > 0);
    if (*merge) {
      check_output(out, "merge OUTPUT");
      towsim::study::merge_shards(shard_files, out);
      std::cout << "merged " << shard_files.size() << " shards into " << out << "\n";
      return kOk;
    }
    if (*table) {
      std::vector<std::pair<std::string, double>> th;
      for (const auto& t : thresholds) th.push_back(parse_threshold(t));
      if (!th.empty() && !stats) throw UsageError("--exceed needs --stats");
      const auto r = towsim::study::read_study_results(study_h5);
      if (stats) towsim::study::print_statistics(r, th, std::cout);
      else towsim::study::print_table(r, csv, std::cout);
      return kOk;
    }
    if (*env) {
      if (env_out->count() > 0) check_output(out, "-o");
      return envelope_command(study_h5, ex, ey, ez, reduce, out, png);
    }
    if (*sob) {
      const auto r = towsim::study::read_study_results(study_h5);
      const auto idx = towsim::study::study_sobol(r, ez, static_cast<std::size_t>(bootstrap));
      std::printf("Sobol indices of %s over %zu base samples (%zu bootstrap resamples, %.0f %% intervals)\n", ez.c_str(),
                  idx.n, idx.bootstrap, idx.level * 100);
      std::printf("%-40s %8s %20s %8s %20s\n", "factor", "S1", "interval", "ST", "interval");
      for (const auto& f : idx.factors)
        std::printf("%-40s %8.4f [%8.4f, %8.4f] %8.4f [%8.4f, %8.4f]\n", f.key.c_str(), f.first, f.first_ci.lo,
                    f.first_ci.hi, f.total, f.total_ci.lo, f.total_ci.hi);
      return kOk;
    }
    if (*run && run_out->count() > 0) check_output(out, "-o");
    const towsim::Model model = towsim::config::load_model_file(config, sets);
    const towsim::config::RunEstimate est = towsim::config::estimate_run(model);
    if ((*check || *run) && !allow_large) towsim::config::check_run_limits(est, {}, config);
    if (*check) {
      std::cout << config << ": ok (" << model.cable.links() << " links, state size " << model.layout.size
                << "; estimate " << est.str() << ")\n";
      return kOk;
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
      return kOk;
    }
    // run
    if (run_out->count() == 0) out = "results/" + std::filesystem::path(config).stem().string() + ".h5";
    make_parent(out);
    const Eigen::VectorXd x0 = towsim::initial_state(model);
    const towsim::RunResult r = towsim::run_simulation(model, x0);
    write_run_checked(out, model, r);
    const double simulated = r.status.code == towsim::RunStatus::Code::ok ? model.sim.duration : r.status.time;
    std::cout << model.name << ": " << r.status.str() << "; " << simulated << " s simulated in "
              << r.wall_seconds << " s wall (" << simulated / r.wall_seconds << "x real time), "
              << r.steps << " steps (" << r.stats.rejected << " rejected, " << r.stats.newton_failures
              << " Newton failures, h " << r.stats.min_step << " .. " << r.stats.max_step << " s); max link drift "
              << r.max_drift << "\n"
              << "wrote " << out << "\n";
    return r.status.code == towsim::RunStatus::Code::ok ? kOk : kDiverged;
  } catch (const towsim::config::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return kInput;
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kInput;
  } catch (const towsim::TrimError& e) {
    std::cerr << config << ": trim failed: " << e.what() << "\n";
    return kNoTrim;
  } catch (const towsim::config::LimitError& e) {
    std::cerr << "refused: " << e.what() << "\n";
    return kTooLarge;
  } catch (const towsim::io::LockError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kLocked;
  } catch (const towsim::io::WriteError& e) {
    std::cerr << "error: output not written: " << e.what() << "\n";
    return kWrite;
  } catch (const towsim::study::CaseReadError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kWrite;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return kError;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kError;
  }
}
