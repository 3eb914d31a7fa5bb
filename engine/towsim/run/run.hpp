// One simulation run: integrate the coupled model from an initial state, record time histories at the
// output rate and cable shapes at the shape interval, and stop a diverging run with its time, component and
// reason (non-finite state, link-length drift past the limit, runaway velocity, step-size underflow).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "towsim/integrate/ode.hpp"
#include "towsim/model/model.hpp"
#include "towsim/run/events.hpp"
#include "towsim/run/stability.hpp"

namespace towsim {

struct TimeHistory {
  std::vector<std::string> names, units;
  std::vector<std::vector<double>> columns;  ///< columns[c][sample]
  std::vector<double> shape_time;            ///< [s]
  std::vector<double> shapes;                ///< [snapshot][joint 0..N][xyz] NED [m]
  std::size_t samples() const { return columns.empty() ? 0 : columns[0].size(); }
  int column(const std::string& name) const;  ///< -1 if absent
};

struct RunStatus {
  enum class Code { ok, diverged, lost_control } code = Code::ok;
  double time = 0.0;
  std::string component, reason;
  std::string str() const;
  /// "ok", "diverged" or "lost_control", as in run and study files.
  const char* name() const { return code == Code::ok ? "ok" : code == Code::diverged ? "diverged" : "lost_control"; }
};

struct RunResult {
  RunStatus status;
  TimeHistory history;
  std::vector<Event> events;  ///< in time order (run/events.hpp)
  Eigen::VectorXd final_state;
  long steps = 0, rejected = 0, evaluations = 0;
  StepStats stats;  ///< accepted and rejected steps, Newton failures, smallest and largest step
  double wall_seconds = 0.0, max_drift = 0.0;
  StabilityReport stability;  ///< the initial state's unstable modes (run/stability.hpp)
  double stability_step_bound = 0.0;  ///< esdirk3's largest step, held down to resolve them [s]
};

struct RunOptions {
  /// Threads inside this run: with more than one, the output samples are computed on a thread of their
  /// own beside the steps (run/recorder.hpp), and esdirk3's Jacobian colours are shared out over all of
  /// them, the recorder's between its samples (parallel/shared_loop.hpp, coupling/newton_matrix.hpp). Only
  /// for a run that is the whole job: a study runs each case on one thread. The results do not depend on
  /// it, bit for bit.
  int threads = 1;
};

RunResult run_simulation(const Model& model, const Eigen::VectorXd& x0, const RunOptions& options = {});

/// Names the part of the model that state index i belongs to ("cable joint 12", "towfish", ...).
std::string state_component(const Model& model, int i);

}  // namespace towsim
