// Weighted least-squares calibration on top of the study engine. Each evaluation runs the chosen trials
// cases of the calibration's study (all cores, one case file each) with the parameters as `--set`
// overrides, and forms one residual per case and target:
//   magnitudes: (towsim / trials - 1) / sigma        angles: (towsim - trials) / sigma
// (a case that does not end ok gives CalibrationDef::failed_residual for each of its targets). NLopt's
// BOBYQA (Powell's bound-constrained quadratic-model method, no derivatives: every evaluation is a set of
// simulations) minimises the sum of squares over parameters scaled to [0, 1]. At the optimum a
// central-difference Jacobian J gives the covariance s^2 (J^T J)^+ with s^2 = sum r^2 / (m - p), hence
// the standard errors and the correlation of the parameters.
//
// Acceptance bands (CalibrationDef::bands): when the least-squares optimum leaves a fitted case outside a
// band, NLopt's COBYLA (Powell's constrained linear-approximation method, no derivatives) minimises the
// same sum of squares from there subject to every case and band, |deviation| <= within. The result is the
// best point found that keeps every band; if none does, the least-squares optimum, marked as such. The
// uncertainty is the same Jacobian's, at that point.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "towsim/calibrate/calibration_def.hpp"
#include "towsim/study/study_def.hpp"
#include "towsim/study/trials.hpp"

namespace towsim::calibrate {

struct Residual {
  int case_number = 0;
  std::string quantity, status;
  double trials = 0, towsim = 0, residual = 0;  ///< trials and towsim in the table's unit
};

/// An out-of-fit check of one case: how far its towfish left its level depth in the turns (the paper's
/// section D; study::towfish_depth_departure). A fit that asks more of the towfish's wing than it has
/// shows here and in no residual.
struct CaseCheck {
  int case_number = 0;
  std::string status;
  double depth_level = 0, depth_departure = 0;  ///< [m]; NaN where the case has no value
};

/// One case's deviation from the trials in one band's quantity: towsim / trials - 1 (magnitudes) or
/// towsim - trials (angles); NaN where the case has no value (it failed before it).
struct BandValue {
  int case_number = 0;
  std::string quantity;
  double deviation = 0, within = 0;
  /// |deviation| - within: <= 0 inside the band; a case without a value is 1 outside.
  double violation() const { return std::isfinite(deviation) ? std::abs(deviation) - within : 1.0; }
};

struct FitResult {
  std::vector<double> initial, x, std_error;
  std::vector<bool> at_bound;     ///< the fitted value lies on (within 1e-6 of the range of) a bound
  Eigen::MatrixXd correlation;    ///< p x p (NaN where a parameter is not identified)
  std::vector<Residual> before, after;  ///< at the initial and the fitted values
  std::vector<CaseCheck> checks;        ///< at the fitted values, one per case
  std::vector<BandValue> bands;         ///< at the fitted values, per case and band (empty without bands)
  bool bands_met = true;                ///< every case inside every band at the fitted values
  std::string band_stop;                ///< what the banded fit did (empty without bands)
  double cost_before = 0, cost = 0;     ///< sum of squared residuals
  int evaluations = 0;
  bool fitted = true;             ///< false: evaluated at the initial values only (calibrate --evaluate-only)
  std::string stop;               ///< why the optimiser stopped
  std::vector<int> cases;         ///< trials cases fitted
};

/// One case left out: the parameters fitted without it, and its residuals predicted by that fit.
struct LeaveOneOut {
  int case_number = 0;
  std::vector<double> x;
  std::vector<Residual> predicted;
  std::vector<BandValue> bands;  ///< the left-out case's deviations in the bands, as predicted (empty without bands)
};

/// Standard errors and correlation of fitted parameters from the Jacobian of the residuals J [m x p] in
/// the parameters' units, at a fit of sum of squares `cost`: the covariance s^2 (J^T J)^-1 with
/// s^2 = cost / (m - p), computed over the parameters scaled by their `ranges` (upper - lower). A
/// parameter in a direction the residuals do not see (singular value below 1e-8 of the largest) has no
/// standard error (NaN), nor correlations.
struct ParameterCovariance {
  std::vector<double> std_error;
  Eigen::MatrixXd correlation;
};
ParameterCovariance parameter_covariance(const Eigen::MatrixXd& J, const std::vector<double>& ranges, double cost);
std::vector<double> parameter_ranges(const CalibrationDef& d);

class Calibrator {
 public:
  /// Work files go to `work_dir` (removed and made again); `jobs` as for towsim study.
  Calibrator(const CalibrationDef& def, std::string work_dir, int jobs, bool progress);

  /// The trials cases with measurements that the definition fits (its `cases`, or all published ones).
  const std::vector<int>& fit_cases() const { return fit_cases_; }
  /// Residuals (in case, then target order) at parameters `x` over trials cases `cases`; with `checks`,
  /// also each case's out-of-fit check.
  std::vector<Residual> evaluate(const std::vector<double>& x, const std::vector<int>& cases,
                                 std::vector<CaseCheck>* checks = nullptr, std::vector<BandValue>* bands = nullptr);
  /// Fits the parameters to `cases` from `start` with at most `max_evaluations` evaluations (the Jacobian
  /// and its 2 p evaluations come on top when `uncertainty`).
  FitResult fit(const std::vector<int>& cases, const std::vector<double>& start, int max_evaluations,
                bool uncertainty = true);
  /// Leave-one-out over the fitted cases, each refit starting from `x`.
  std::vector<LeaveOneOut> leave_one_out(const std::vector<double>& x, int max_evaluations);
  int evaluations() const { return evaluations_; }

 private:
  const CalibrationDef& def_;
  std::string work_dir_;
  int jobs_;
  bool progress_;
  study::StudyDef study_;
  std::vector<study::TrialsCase> trials_;
  std::vector<long> study_row_;  ///< row of the study's case table of each trials case (-1: none)
  std::vector<int> fit_cases_;
  int evaluations_ = 0;
  Eigen::MatrixXd jacobian(const std::vector<double>& x, const std::vector<int>& cases, std::size_t m);
  /// From the least-squares optimum `x`, which leaves a case outside a band, the least sum of squares that
  /// keeps every case in the bands: false (x kept) if COBYLA finds no such point; `stop` says which.
  bool fit_in_bands(const std::vector<int>& cases, std::vector<double>& x, int max_evaluations, std::string& stop);
};

/// The largest violation over `bands` (<= 0: all inside), each band narrowed by `safety` of its width.
double worst_violation(const std::vector<BandValue>& bands, double safety = 0.0);

/// How far inside its bands (as a fraction of each band's width) the banded fit keeps every case: the
/// least sum of squares within the bands lies on an edge, and the calibration file's six significant
/// digits move a case by up to about 1e-6 of its value, which put case 1's level towfish speed at 1.050002
/// with a 5 % band (2026-12-25). 1e-4 of a 5 % band is 5e-6.
constexpr double kBandSafety = 1e-4;

/// Sum of squared residuals.
double cost_of(const std::vector<Residual>& r);

}  // namespace towsim::calibrate
