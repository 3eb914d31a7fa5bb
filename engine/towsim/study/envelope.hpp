// Envelope maps: a quantity over two factors of a study, one cell per pair of levels, with the cells whose
// cases failed marked by status. A map is drawn only where it means something: the study's cases must lie
// on levels (not a sampled design), and a cell that holds several cases (the study varies other factors)
// is reduced by max or min only when asked to.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "towsim/study/results.hpp"
#include "towsim/study/units.hpp"

namespace towsim::study {

struct Envelope {
  std::string study, x, y, z, reduce;  ///< reduce: "max", "min", or "" when every cell holds one case
  std::string study_path;                ///< the study file
  std::string x_units, y_units;
  DisplayUnit z_units;
  std::vector<std::string> reduced_over;        ///< the factors that vary within a cell
  std::vector<double> xs, ys;
  std::vector<std::vector<double>> value;       ///< value[iy][ix] in z_units, NaN where no successful case
  std::vector<std::vector<std::string>> state;  ///< "ok", a failure status (the most severe), or "empty"
  std::vector<std::vector<std::size_t>> cases, failed;  ///< cases in each cell, and those not ok
  /// The power-limited region: each cell's largest power_limited_fraction [-] over its successful cases
  /// (> 0: the engine ran out of power); NaN without a tow vehicle.
  std::vector<std::vector<double>> power_limited;
  /// Title of the map: quantity, reduction and study.
  std::string title() const;
};

/// z over (x, y). `reduce` is "max", "min" or "" (not given: refused when a cell holds several cases).
/// A cell with any failed case carries the failure (the first by severity: error, infeasible, diverged,
/// lost_control). Throws std::runtime_error with what cannot be drawn and what to do instead.
Envelope envelope(const StudyResults& r, const std::string& x, const std::string& y, const std::string& z,
                  const std::string& reduce, UnitSystem u = UnitSystem::si);

/// x, y, <reduce>_<z>_<units>, state, power_limited_fraction (full precision).
void write_envelope_csv(const Envelope& e, std::ostream& os);

}  // namespace towsim::study
