// The towsim commands, one function each, called by main.cpp once the command line is parsed. Each returns
// its exit code (common.hpp) or throws; main.cpp maps exceptions to exit codes.
#pragma once
#include <string>
#include <vector>

#include "towsim/config/source.hpp"
#include "towsim/model/model.hpp"

namespace towsim::cli {

struct RunArgs {
  std::string config, out;
  std::vector<std::string> sets;
  bool out_given = false, allow_large = false, json = false;
  int jobs = 1;  ///< threads inside the run (0: all cores): the recorder's and the Jacobian's, run/run.hpp
};
int run_command(const RunArgs& a);
int trim_command(const RunArgs& a);
int check_command(const RunArgs& a);

struct StudyArgs {
  std::string file, out, shard = "1/1", fail_on = "error";
  std::vector<std::string> sets;
  int jobs = 0;
  bool out_given = false, list = false, resume = false, fail_fast = false, quiet = false, allow_large = false;
};
int study_command(const StudyArgs& a);
/// What a YAML file defines, from its top-level keys: a calibration (`parameters`, `targets`), a study
/// (`factors`, `design`; or `base` without a configuration's keys), a run configuration (`simulation`,
/// `cable`, `vehicle`, `include`, ...), or unknown (the loader then lists what is missing).
enum class DefinitionKind { configuration, study, calibration, unknown };
DefinitionKind definition_kind(const YAML::Node& root);
/// A UsageError, saying which command runs and checks it, when `path` (whose top level is `root`)
/// defines something else than `want`.
void require_kind(const std::string& path, const YAML::Node& root, DefinitionKind want);
void require_kind(const std::string& path, DefinitionKind want);
/// The model of the configuration `source` read from `path` (config::load_model). A file without
/// `simulation` (here or in a file included) is a part of a configuration (a cable, vehicle or towfish
/// file to include, a calibration to name): its problems are one, not one per key it lacks.
Model load_configuration(const std::string& path, const config::Source& source);
/// The run configuration at `path` with `sets` applied, read once; a UsageError if it is a study or a
/// calibration.
config::Source configuration_source(const std::string& path, const std::vector<std::string>& sets);
/// Validates a study file and every case's configuration, and prints its estimated size.
int check_study_command(const std::string& file, const std::vector<std::string>& sets, bool allow_large);
/// Validates a calibration definition and its study with the parameters at their initial values and bounds.
int check_calibration_command(const std::string& file, const std::vector<std::string>& sets, bool allow_large);
int merge_command(const std::string& out, const std::vector<std::string>& shards);
/// Prints case `id`'s resolved configuration (YAML) of the study file.
int case_command(const std::string& study_h5, long long id);

struct TableArgs {
  std::string file, units = "si", quantities;
  std::vector<std::string> thresholds;
  bool csv = false, stats = false, trials = false, quantities_given = false;
};
int table_command(const TableArgs& a);

struct EnvelopeArgs {
  std::string file, x, y, z, reduce, out, png, units = "si";
  bool out_given = false;
};
int envelope_command(const EnvelopeArgs& a);
int sobol_command(const std::string& file, const std::string& z, long long bootstrap, double max_width);

struct PlotArgs {
  std::string file, out, x, y, z, reduce, units = "si";
  long long case_id = -1;
  std::vector<double> times;
  bool out_given = false;
};
int plot_command(const PlotArgs& a);

struct CalibrateArgs {
  std::string file, out;
  int jobs = 0, max_evaluations = 0;
  bool out_given = false, leave_one_out = false, evaluate_only = false, quiet = false;
};
struct UncertaintyArgs {
  std::string file, cases, out = "results/uncertainty";
  std::vector<std::string> quantities{"rmv_depth_level", "rmv_depth_turn_min", "rmv_pitch_level", "rmv_pitch_turn_max",
                                      "rmv_roll_level", "rmv_roll_turn_extreme"};
  int jobs = 0;
  bool quiet = false;
};
/// towsim uncertainty: prediction bands of the trials cases over a sampled study (uncertainty_command.cpp).
int uncertainty_command(const UncertaintyArgs& a);

/// towsim calibrate: fits a calibration definition's parameters to the trials (calibrate_command.cpp).
int calibrate_command(const CalibrateArgs& a);

struct FiguresArgs {
  std::string file, out = "results/figures", uncertainty;
  std::vector<long long> cases;
};
/// Every figure of a study or run file into a folder (postprocess/figures.py, docs/figures.md).
int figures_command(const FiguresArgs& a);

}  // namespace towsim::cli
