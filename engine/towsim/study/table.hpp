// The paper's Table 1 style summary of a study (one line per case: factors, status and the chosen
// quantities, with aligned headers and units on every column), its CSV (the same columns at full
// precision) and Monte Carlo statistics (mean, standard deviation, percentiles, and the probability of
// exceeding a threshold with its 95 % Wilson score interval). All in one unit system (units.hpp).
#pragma once
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "towsim/study/results.hpp"
#include "towsim/study/units.hpp"

namespace towsim::study {

/// The quantities of the default table: the paper's Table 1 (tension, depth, speed, attitude in level
/// flight and in the turn) and, when the study has a tow vehicle, its rpm, depth, roll and power limit.
std::vector<std::string> table1_quantities(const StudyResults& r);

/// "all" or a comma-separated list of quantity names (checked against the file).
std::vector<std::string> parse_quantities(const StudyResults& r, const std::string& list);

void print_table(const StudyResults& r, const std::vector<std::string>& quantities, UnitSystem u, std::ostream& os);
void print_table_csv(const StudyResults& r, const std::vector<std::string>& quantities, UnitSystem u,
                     std::ostream& os);

/// A threshold for P(quantity > value), the value in the shown units.
struct Threshold {
  std::string quantity;
  double value = 0.0;
};

/// Wilson score interval for k successes out of n at the two-sided level 0.95.
std::pair<double, double> wilson_interval(std::size_t k, std::size_t n);

void print_statistics(const StudyResults& r, const std::vector<Threshold>& thresholds, UnitSystem u,
                      std::ostream& os);

/// The same statistics as CSV, full precision in the units `u`: quantity,units,n,mean,sd,p5,p50,p95,min,
/// max,threshold,p_exceed,above,p_exceed_low95,p_exceed_high95; a quantity has one row per --exceed
/// threshold given for it (the exceedance cells empty when none).
void print_statistics_csv(const StudyResults& r, const std::vector<Threshold>& thresholds, UnitSystem u,
                          std::ostream& os);

}  // namespace towsim::study
