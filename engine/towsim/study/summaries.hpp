// Summaries of a study file: the paper's Table 1 style table, Monte Carlo statistics (percentiles and
// exceedance of each extreme), envelope maps over two factors with infeasible cells marked, and Sobol
// indices of a Saltelli study.
#pragma once
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "towsim/study/sensitivity.hpp"

namespace towsim::study {

struct StudyResults {
  std::string name, design;
  std::vector<std::string> keys;                 ///< factor keys (design factors first, then tied)
  std::size_t design_factors = 0;
  std::vector<long long> case_id;
  std::vector<std::vector<double>> factors;      ///< factors[column][case]
  std::vector<std::string> status, reason, role;
  std::map<std::string, std::vector<double>> q;  ///< Table 1 quantities by name
  std::map<std::string, std::string> units;
  std::size_t cases() const { return case_id.size(); }
};

StudyResults read_study_results(const std::string& path);

/// Table 1 style: per case the factors, status, level-flight values and turn extremes (tension in N and
/// lb, depth, towfish speed, roll and pitch in deg); CSV with full precision when csv is true.
void print_table(const StudyResults& r, bool csv, std::ostream& os);

/// Count, mean, 5/50/95th percentiles and min/max of each quantity over the successful cases, and the
/// fraction of cases above each threshold given as {quantity, value}.
void print_statistics(const StudyResults& r, const std::vector<std::pair<std::string, double>>& thresholds,
                      std::ostream& os);

struct Envelope {
  std::string x, y, z, reduce;
  std::vector<double> xs, ys;
  std::vector<std::vector<double>> value;       ///< value[iy][ix], NaN where no successful case
  std::vector<std::vector<std::string>> state;  ///< "ok", "diverged", "infeasible", "error", "empty"
  /// Largest power-limited fraction of the cell's successful cases [-]; NaN without a tow vehicle.
  std::vector<std::vector<double>> power_limited;
};

/// z reduced (max or min) over all cases at each (x, y); a cell with any failed case carries the failure.
/// The power-limited region: each cell's largest power_limited_fraction (> 0: the engine ran out of power).
Envelope envelope(const StudyResults& r, const std::string& x, const std::string& y, const std::string& z,
                  const std::string& reduce);
void write_envelope_csv(const Envelope& e, std::ostream& os);

SobolIndices study_sobol(const StudyResults& r, const std::string& z, std::size_t bootstrap);

}  // namespace towsim::study
