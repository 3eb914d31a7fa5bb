// A calibration definition (YAML in studies/): the named uncertain parameters of a configuration, fitted
// to the published sea-trials cases by weighted least squares on top of a study over the trials inputs.
// Format (docs/calibration.md):
//
//   name: trials-1998
//   study: table1.yaml                       # a list study over the trials inputs (relative to this file)
//   trials: {inputs: ../data/trials-table1-inputs.csv, measurements: ../data/trials-table1-calibration.csv}
//   cases: [1, 3, 4, 6, 7, 9, 10, 12]        # optional: the default is every case with measurements
//   parameters:
//     - {key: cable.loading.normal_drag_coeff, initial: 0.5, lower: 0.1, upper: 1.5}
//   fixed:                                   # optional: settings the fit is made with, not fitted, and
//     - {key: vehicle.control.depth.ki, value: 0}   # written into the calibration file beside the fit
//   targets:                                 # a Table 1 quantity and its weight 1 / sigma
//     - {quantity: tension_top_level, sigma: 0.03}    # relative for magnitudes (3 %)
//     - {quantity: rmv_roll_turn_extreme, sigma: 3}   # in deg for angles (the table's unit)
//   bands:                                   # optional: acceptance bands the fit must keep every case in
//     - {quantity: tension_top_level, within: 0.05}   # relative for magnitudes, in deg for angles
//   optimizer: {max_evaluations: 60, xtol_rel: 1e-3, jacobian_step: 0.02}
#pragma once
#include <string>
#include <vector>

namespace towsim::calibrate {

struct Parameter {
  std::string key;
  double initial = 0, lower = 0, upper = 0;
};

/// A setting applied to every case before the fit and written into the calibration file: a structural choice
/// the fitted values depend on (a controller term switched off), not a parameter the fit moves.
struct FixedSetting {
  std::string key, value;
};

struct Target {
  std::string quantity;  ///< a Table 1 quantity (study::trials_quantities())
  double sigma = 0;      ///< relative (magnitudes) or in the table's unit (angles)
};

/// An acceptance band: every fitted case's `quantity` within `within` of the trials' value (relative for
/// magnitudes, in the table's unit for angles). With bands, the fit is the least-squares one if that keeps
/// every case inside them; otherwise the least sum of squares that does (fit.hpp).
struct AcceptanceBand {
  std::string quantity;
  double within = 0;
};

struct CalibrationDef {
  std::string name, file, text;
  std::string study_path, inputs_csv, measurements_csv;  ///< resolved paths
  std::vector<int> cases;                                ///< trials case numbers to fit (empty: all published)
  std::vector<Parameter> parameters;
  std::vector<FixedSetting> fixed;
  std::vector<Target> targets;
  std::vector<AcceptanceBand> bands;
  int max_evaluations = 60;
  double xtol_rel = 1e-3;
  double jacobian_step = 0.02;    ///< central-difference step, as a fraction of each parameter's range
  double failed_residual = 10.0;  ///< the residual of each target of a case that did not end ok
};

/// Reads and validates a calibration definition; a config::ConfigError names file, line, key and value.
CalibrationDef load_calibration(const std::string& path);
CalibrationDef load_calibration_string(const std::string& text, const std::string& name);

}  // namespace towsim::calibrate
