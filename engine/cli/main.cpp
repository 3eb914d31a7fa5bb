// towsim command line: parses the commands and their options (CLI11) and maps what they throw to the
// documented exit codes (docs/exit-codes.md). The commands are in run_commands.cpp, study_commands.cpp
// and result_commands.cpp.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <iostream>
#include <new>

#include "commands.hpp"
#include "common.hpp"
#include "nav_commands.hpp"
#include "towsim/config/error.hpp"
#include "towsim/io/cf.hpp"
#include "towsim/io/h5_file.hpp"
#include "towsim/io/output_lock.hpp"
#include "towsim/study/executor.hpp"
#include "towsim/study/results.hpp"
#include "towsim/study/study_def.hpp"
#include "towsim/trim/trim.hpp"

using namespace towsim::cli;

// Case ids run from 0; a study holds at most kMaxStudyCases.
constexpr long long kMaxCaseId = static_cast<long long>(towsim::study::kMaxStudyCases) - 1;

int main(int argc, char** argv) {
  // A write past the file size limit (ulimit -f) then fails with EFBIG, as on a full disk, and the output is
  // reported not written (exit 6) instead of the process dying of SIGXFSZ without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"towsim: coupled tow vehicle, cable and towfish simulation"};
  app.require_subcommand(1);
  app.option_defaults()->disable_flag_override();  // a flag takes no value: --allow-large=3 is an error
  app.set_version_flag("--version", towsim::io::program_version(), "Print the version and git commit, and exit");
  const std::string large_help = "Run even when the estimated size is beyond the limits (docs/exit-codes.md)";
  const std::string set_help = "Override a configuration key: key.path=value (repeatable)";
  const std::string units_help = "Units of the values shown: si (N, m, m/s, rad) or trials (lbf, m, kn, deg)";

  RunArgs ra;
  auto* run = app.add_subcommand("run", "Simulate one configuration and write its time histories to HDF5");
  run->add_option("config", ra.config, "Run configuration (YAML)")->required()->check(CLI::ExistingFile);
  run->add_option("--set", ra.sets, set_help);
  auto* run_out = run->add_option("-o,--output", ra.out, "Output HDF5 file (default results/STEM-run.h5, STEM the configuration file's name without .yaml)");
  run->add_flag("--allow-large", ra.allow_large, large_help);
  run->add_option("-j,--jobs", ra.jobs, "Threads inside this run: the output samples on one, esdirk3's Jacobian shared out over all (default 1, 0: all cores); "
                  "the results do not depend on it")->check(count_check(0, 1024, "-j"));

  auto* trim = app.add_subcommand("trim", "Compute the steady straight-tow state");
  trim->add_option("config", ra.config, "Run configuration (YAML)")->required()->check(CLI::ExistingFile);
  trim->add_option("--set", ra.sets, set_help);
  trim->add_flag("--json", ra.json, "Print the steady state as JSON");

  auto* check = app.add_subcommand("check", "Validate a configuration, a study (every case) or a calibration, with the estimated size, and exit");
  check->add_option("config", ra.config, "Run configuration, study or calibration definition (YAML)")->required()->check(CLI::ExistingFile);
  check->add_option("--set", ra.sets, set_help);
  check->add_flag("--allow-large", ra.allow_large, "Report ok even when the estimated size is beyond the limits (docs/exit-codes.md)");

  auto* preview = app.add_subcommand("preview", "Write the waypoints of a configuration's pattern (survey, figure 8, list) to CSV and PNG");
  std::string preview_png, preview_csv;
  preview->add_option("config", ra.config, "Run configuration (YAML) with vehicle.guidance in a waypoint mode")->required()->check(CLI::ExistingFile);
  preview->add_option("--set", ra.sets, set_help);
  auto* preview_out = preview->add_option("-o,--output", preview_csv, "Waypoint CSV (default results/<config name>-waypoints.csv)");
  preview->add_option("--png", preview_png, "Also draw the pattern (Debian python3-matplotlib)")->check(named_output());

  auto* summary = app.add_subcommand("summary", "Print the Table 1 quantities and events stored in a run file");
  std::string run_h5;
  bool summary_json = false;
  summary->add_option("file", run_h5, "Run HDF5 file (towsim run)")->required()->check(CLI::ExistingFile);
  summary->add_flag("--json", summary_json, "As JSON");

  CalibrateArgs ca;
  auto* cal = app.add_subcommand("calibrate", "Fit named parameters to the published trials cases (weighted least squares)");
  cal->add_option("calibration", ca.file, "Calibration definition (YAML, docs/calibration.md)")->required()->check(CLI::ExistingFile);
  auto* cal_out = cal->add_option("-o,--output", ca.out, "Calibration file to write (default results/calibration/<name>.yaml)");
  cal->add_option("-j,--jobs", ca.jobs, "Worker threads (default 0: all cores)")->check(count_check(0, 1024, "-j"));
  cal->add_option("--max-evaluations", ca.max_evaluations, "Most objective evaluations (default: the definition's)")
      ->check(count_check(1, 100000, "--max-evaluations"));
  cal->add_flag("--leave-one-out", ca.leave_one_out, "Also refit without each case in turn and predict it (over-fitting check)");
  cal->add_flag("--evaluate-only", ca.evaluate_only, "Print the residuals at the initial values, fit nothing, write nothing");
  cal->add_flag("-q,--quiet", ca.quiet, "No progress output");

  UncertaintyArgs ua;
  auto* unc = app.add_subcommand("uncertainty", "Bands of the trials cases' predictions over a sampled study of the unlogged fuel, ballast and BG");
  unc->add_option("study", ua.file, "Sampled study (monte_carlo, latin_hypercube, sobol) of the tow vehicle's state")->required()->check(CLI::ExistingFile);
  unc->add_option("--cases", ua.cases, "List study over the trials inputs (studies/table1.yaml)")->required()->check(CLI::ExistingFile);
  unc->add_option("-o,--output", ua.out, "Folder of the per-case study files and the bands CSV (default results/uncertainty)");
  unc->add_option("-j,--jobs", ua.jobs, "Worker threads (default 0: all cores)")->check(count_check(0, 1024, "-j"));
  unc->add_option("--quantities", ua.quantities, "Table 1 quantities to band (default RMV depth, pitch and roll, level and turn)");
  unc->add_flag("-q,--quiet", ua.quiet, "No progress output");

  StudyArgs sa;
  auto* study = app.add_subcommand("study", "Run a study: expand its cases and run them on all cores");
  study->add_option("study", sa.file, "Study definition (YAML)")->required()->check(CLI::ExistingFile);
  study->add_option("-j,--jobs", sa.jobs, "Worker threads (default 0: all cores)")->check(count_check(0, 1024, "-j"));
  auto* study_out = study->add_option("-o,--output", sa.out, "Study HDF5 file (default results/<study name>.h5)");
  study->add_option("--set", sa.sets, "Override a key of the base configuration for every case: key.path=value");
  study->add_option("--shard", sa.shard, "Run slice K of N (K/N, 1-based) for job arrays; join with 'towsim merge'");
  study->add_option("--fail-on", sa.fail_on,
                    "Exit 9 when a case ends with one of these statuses: a comma-separated list of error, infeasible, "
                    "diverged, lost_control, or none (default: error)");
  study->add_flag("--list", sa.list, "Print the case table and exit");
  study->add_flag("--resume", sa.resume, "Keep the cases an interrupted run finished (same configuration); run the rest");
  study->add_flag("--fail-fast", sa.fail_fast, "Stop at the first case that does not end ok (any status but ok, infeasible too; exit 5)");
  study->add_flag("-q,--quiet", sa.quiet, "No progress output");
  study->add_flag("--allow-large", sa.allow_large, large_help);

  std::string out, study_h5;
  std::vector<std::string> shard_files;
  auto* merge = app.add_subcommand("merge", "Join the shard outputs of one study into one file");
  merge->add_option("output", out, "Merged study HDF5 file")->required();
  merge->add_option("shards", shard_files, "Shard output files (their .d case directories must exist)")
      ->required();

  long long case_id = -1;
  auto* cas = app.add_subcommand("case", "Print a study case's resolved configuration (YAML, to re-run with towsim run)");
  cas->add_option("file", study_h5, "Study HDF5 file")->required()->check(CLI::ExistingFile);
  cas->add_option("id", case_id, "Case id, from 0 (towsim table lists them; in the table1 study id k is trials case k + 1)")->required()->check(count_check(0, kMaxCaseId, "id"));

  TableArgs ta;
  auto* table = app.add_subcommand("table", "Print the Table 1 style summary of a study file, one line per case");
  table->add_option("file", ta.file, "Study HDF5 file")->required()->check(CLI::ExistingFile);
  table->add_option("--units", ta.units, units_help)->check(CLI::IsMember({"si", "trials"}));
  auto* table_quantities =
      table->add_option("--quantities", ta.quantities, "Columns: 'all' or a comma-separated list (default: Table 1)");
  table->add_flag("--csv", ta.csv, "Comma-separated values of the same columns, full precision (with --trials: one row per quantity and trials case; with --stats: one per quantity and --exceed threshold)");
  table->add_flag("--trials", ta.trials, "Tables 1a-c against the sea trials (data/trials-table1-*.csv); the default for the table1 study");
  table->add_flag("--stats", ta.stats, "Mean, standard deviation, percentiles over the cases (Monte Carlo studies)");
  table->add_option("--exceed", ta.thresholds,
                    "With --stats: QUANTITY=VALUE (VALUE in --units), print P(quantity > value) with a 95 % interval");

  EnvelopeArgs ea;
  auto* env = app.add_subcommand("envelope", "Map a quantity over two factors (CSV, and a PNG heat map)");
  env->add_option("file", ea.file, "Study HDF5 file")->required()->check(CLI::ExistingFile);
  env->add_option("--x", ea.x, "Factor key on the x axis")->required();
  env->add_option("--y", ea.y, "Factor key on the y axis")->required();
  env->add_option("--z", ea.z, "Quantity (e.g. tension_top_turn_max, speed_turn_min, roll_turn_max_abs)")->required();
  env->add_option("--reduce", ea.reduce, "max or min over the other factors (needed when the study varies more)")
      ->check(CLI::IsMember({"max", "min"}));
  env->add_option("--units", ea.units, units_help)->check(CLI::IsMember({"si", "trials"}));
  auto* env_out = env->add_option("-o,--output", ea.out, "CSV file (default: standard output, none with --png)");
  env->add_option("--png", ea.png, "Draw a heat map (Debian python3-matplotlib)")->check(named_output());

  std::string sobol_z;
  long long bootstrap = 1000;
  double max_width = 0.1;
  auto* sob = app.add_subcommand("sobol", "First-order and total Sobol indices of a Saltelli study");
  sob->add_option("file", study_h5, "Study HDF5 file")->required()->check(CLI::ExistingFile);
  sob->add_option("--z", sobol_z, "Quantity")->required();
  sob->add_option("--bootstrap", bootstrap, "Bootstrap resamples for the 95 % intervals (0 to 100000)")
      ->check(count_check(0, 100000, "--bootstrap"));
  sob->add_option("--max-width", max_width, "Flag an index whose interval is wider than this (default 0.1)")
      ->check(positive_check());

  PlotArgs pa;
  auto* plot = app.add_subcommand("plot", "Plot a run or a study case (time histories, cable shapes) or an envelope map");
  plot->add_option("file", pa.file, "Run or study HDF5 file")->required()->check(CLI::ExistingFile);
  auto* plot_out = plot->add_option("-o,--output", pa.out, "PNG file (default: next to the input)");
  plot->add_option("--case", pa.case_id, "Study case id, from 0 (default: every case of the study)")
      ->check(count_check(0, kMaxCaseId, "--case"));
  plot->add_option("--times", pa.times, "Run file: times of the cable shapes [s] (default: up to 6 snapshots)")
      ->delimiter(',');
  plot->add_option("--x", pa.x, "Envelope map: factor key on the x axis");
  plot->add_option("--y", pa.y, "Envelope map: factor key on the y axis");
  plot->add_option("--z", pa.z, "Envelope map: quantity");
  plot->add_option("--reduce", pa.reduce, "Envelope map: max or min over the other factors")
      ->check(CLI::IsMember({"max", "min"}));
  plot->add_option("--units", pa.units, units_help)->check(CLI::IsMember({"si", "trials"}));

  FiguresArgs fa;
  auto* figures = app.add_subcommand("figures", "Draw every figure of a study or run file into a folder (docs/figures.md)");
  figures->add_option("file", fa.file, "Study or run HDF5 file")->required()->check(CLI::ExistingFile);
  figures->add_option("-o,--output", fa.out, "Folder of the PNGs (default results/figures)");
  figures->add_option("--case", fa.cases, "Study case id, from 0, to draw Fig. 3 of (repeatable; default every case of a study of up to 20)");
  figures->add_option("--uncertainty", fa.uncertainty, "Percentile CSV (case,quantity,units,p5,p50,p95,trials) for the uncertainty bands")
      ->check(CLI::ExistingFile);

  // Two mistakes CLI11 would not name: a first word that is no command (it says only that a subcommand is
  // required, or prints the help), and --version with other arguments (it prints and ignores them).
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "error: '" << argv[1] << "' is not a towsim command (the commands: " << names
                << ")\nrun 'towsim --help' for the options\n";
      return kInput;
    }
  }
  if (argc > 2 && std::find(argv + 1, argv + argc, std::string("--version")) != argv + argc) {
    std::cerr << "error: --version takes nothing else (give it alone)\nrun 'towsim --help' for the options\n";
    return kInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Every command-line mistake is exit 2 (CLI11's own codes are not used).
    std::string what = e.what();
    const std::string override_text = " was given a disallowed flag override";
    if (const auto at = what.find(override_text); at != std::string::npos)
      what = "--" + what.substr(0, at) + " is a flag and takes no value (give it alone)";
    // CLI11 reads '-q=1' as the flag -q and then '-=1' as more short flags: name the argument as given.
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a.size() > 2 && a[0] == '-' && a[1] != '-' && a[2] == '=') {
        what = "'" + a + "': a short option takes no '=' (a flag alone, as '" + a.substr(0, 2) +
               "'; a value after a space, as '" + a.substr(0, 2) + " " + a.substr(3) + "')";
        break;
      }
    }
    std::cerr << "error: " << what << "\nrun 'towsim --help' or 'towsim COMMAND --help' for the options\n";
    return kInput;
  }
  try {
    ra.out_given = run_out->count() > 0;
    sa.out_given = study_out->count() > 0;
    ea.out_given = env_out->count() > 0;
    pa.out_given = plot_out->count() > 0;
    ca.out_given = cal_out->count() > 0;
    ta.quantities_given = table_quantities->count() > 0;
    if (*run) return run_command(ra);
    if (*trim) return trim_command(ra);
    if (*check) return check_command(ra);
    if (*study) return study_command(sa);
    if (*cal) return calibrate_command(ca);
    if (*unc) return uncertainty_command(ua);
    if (*merge) return merge_command(out, shard_files);
    if (*cas) return case_command(study_h5, case_id);
    if (*table) return table_command(ta);
    if (*env) return envelope_command(ea);
    if (*sob) return sobol_command(study_h5, sobol_z, bootstrap, max_width);
    if (*preview) {
      if (preview_out->count() > 0) check_output(preview_csv, "-o");
      else make_parent("results/x");
      return preview_command(ra.config, ra.sets, preview_csv, preview_png);
    }
    if (*summary) return summary_command(run_h5, summary_json);
    if (*figures) return figures_command(fa);
    return plot_command(pa);
  } catch (const towsim::config::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return e.infeasible() ? kNoTrim : kInput;
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kInput;
  } catch (const towsim::study::QueryError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kInput;
  } catch (const towsim::TrimError& e) {
    std::cerr << ra.config << ": trim failed: " << e.what() << "\n";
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
