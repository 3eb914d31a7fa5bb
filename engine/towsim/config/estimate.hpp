// Before a run or a study starts: its size estimated from the configuration alone (step count, output
// samples, memory and file size), checked against stated limits, so that a typo such as `rate_hz: 1e9`
// or `step_s: 1e-9` is refused with the estimate instead of running for days or exhausting memory.
// The limits are the defaults below; the command line's --allow-large goes past them.
#pragma once
#include <stdexcept>
#include <string>

#include "towsim/model/model.hpp"

namespace towsim::config {

struct RunLimits {
  double max_steps = 5e7;        ///< integration steps per run (~1.5 h of the default case on one core)
  double max_bytes = 2e9;        ///< memory held by a run's histories and shapes (and its output file)
  double max_cases = 1e5;        ///< cases per study
  double max_study_bytes = 2e10; ///< a study's case files plus its study file
};

struct RunEstimate {
  double steps = 0;           ///< integration steps (error-controlled: at a typical step, at most max_step_s)
  double samples = 0;         ///< output times
  double shape_samples = 0;   ///< cable shape snapshots
  double bytes = 0;           ///< histories + shapes in memory, about the output file size too
  double seconds = 0;         ///< rough single-core wall time (calibrated on five shipped configurations)
  bool adaptive = false;      ///< error-controlled steps: `steps` is a typical count, not a known one
  std::string str() const;
};

/// The size of one run of `m`.
RunEstimate estimate_run(const Model& m);

/// Refusal of a run or study beyond the limits: the message holds the estimate and the way past it.
class LimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws LimitError when `e` is beyond `limits` (`what` names the run in the message).
void check_run_limits(const RunEstimate& e, const RunLimits& limits, const std::string& what);

/// "12.3 MB", "4.1 GB": a byte count for messages.
std::string human_bytes(double bytes);
/// "45 s", "3.2 h": a duration for messages.
std::string human_seconds(double seconds);

}  // namespace towsim::config
