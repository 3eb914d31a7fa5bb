// What a study keeps of one run: its status, the paper's Table 1 style quantities (level flight before
// the turn, extremes in the turn) and the extremes of each recorded channel with their times.
//
// From the samples' phases (model/guidance.hpp, run/events.hpp): "level" is the mean over the level
// samples in the level window (phases.level_window_s) before the first turn (the end of the run for a
// straight tow; NaN for a straight run that failed); "turn" values are extremes over the turn and
// transition samples from the first turn on (the whole run for a straight tow).
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "towsim/model/model.hpp"
#include "towsim/run/run.hpp"

namespace towsim {

struct Quantity {
  std::string name, units;
};

/// The Table 1 quantities, in the order CaseSummary::values holds them.
const std::vector<Quantity>& summary_quantities();
/// The channels whose extremes a study keeps (also their time histories, if asked).
const std::vector<Quantity>& summary_channels();

struct CaseSummary {
  std::string status = "ok";  ///< ok | diverged | lost_control | infeasible | error
  std::string reason;
  double failure_time = std::numeric_limits<double>::quiet_NaN();  ///< [s] simulated; NaN unless the run failed
  std::vector<double> values;   ///< summary_quantities(), NaN where not available
  std::vector<double> extrema;  ///< per summary channel: min, t_min, max, t_max
};

CaseSummary summarize(const Model& model, const RunResult& run);

/// The start of the configured turn (the one-turn manoeuvre, the prescribed tow point's) [s], or -1 for none.
double configured_turn_start(const Model& model);

/// A configured turn (the one-turn manoeuvre, the prescribed tow point's) that begins at or after the run's
/// end: the run flies straight and every turn value is NaN. The warning, naming the keys, or "".
std::string turn_after_end(const Model& model);

}  // namespace towsim
